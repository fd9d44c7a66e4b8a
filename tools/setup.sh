#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs what apflight needs on Debian 12. Idempotent: when everything is
# present it only runs a few dpkg queries (well under a second).
#
#   tools/setup.sh flight   what building and flying the SITL needs (`make sitl`)
#   tools/setup.sh [test]   that plus what the tests, benchmarks and CI need (`make test`):
#                           GoogleTest, Google Benchmark, the npm ULog reader, clang-format
#                           and the tools/setup.d fragments (Fast DDS, clang, cross toolchain)
#   APFLIGHT_SETUP_LIST=1 tools/setup.sh PROFILE
#                           prints the Debian packages the profile installs, installs nothing
#                           (tools/setup_cost.sh measures their size)
#
# SUNDIALS: Debian's libsundials-dev depends on MPI, PETSc, hypre and gfortran
# (~570 MB). We only need CVODE + the serial N_Vector, both shipped as static
# libraries inside the libsundials-dev .deb itself, so we download that one
# package and unpack it into a project-local sysroot (build/deps/sundials).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
profile="${1:-test}"
case "$profile" in
  flight | test) ;;
  *) echo "setup: unknown profile '$profile' (expected flight or test)" >&2; exit 2 ;;
esac

# The SITL flight: compiler and build tools, the libraries the flight binaries link, the
# generators (Kconfig, msg, params) and matplotlib for the flight figures.
flight_packages=(
  cmake ninja-build g++ pkg-config python3 git
  libeigen3-dev cyclonedds-dev cyclonedds-tools
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  python3-kconfiglib python3-matplotlib python3-numpy python3-yaml
)
# Only the tests, the benchmarks and `make format`.
test_packages=(libgtest-dev libbenchmark-dev clang-format)

apt_updated=0
apt_update_once() {
  if [ "$apt_updated" = 0 ]; then
    apt-get update -qq
    apt_updated=1
  fi
}

# install_packages PKG...: installs the Debian packages among PKG that are missing.
install_packages() {
  if [ "${APFLIGHT_SETUP_LIST:-}" = 1 ]; then
    printf '%s\n' "$@"
    return 0
  fi
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" != 0 ]; then
    echo "setup: need root to install packages (run: sudo $0)" >&2
    exit 1
  fi
  apt_update_once
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

install_packages "${flight_packages[@]}"
listing() { [ "${APFLIGHT_SETUP_LIST:-}" = 1 ]; }

# Project-local SUNDIALS sysroot.
sundials_root="$top/build/deps/sundials"
if ! listing && [ ! -f "$sundials_root/usr/lib/x86_64-linux-gnu/libsundials_cvode.a" ]; then
  echo "setup: unpacking libsundials-dev into $sundials_root"
  tmp="$(mktemp -d)"
  chmod 777 "$tmp"
  ( cd "$tmp" && { apt-get download -qq libsundials-dev 2>/dev/null || { apt_update_once; apt-get download -qq libsundials-dev; }; } )
  mkdir -p "$sundials_root"
  dpkg-deb -x "$tmp"/libsundials-dev_*.deb "$sundials_root"
  rm -rf "$tmp"
fi

[ "$profile" = flight ] && exit 0

install_packages "${test_packages[@]}"
# Node.js/npm: the machine image may ship its own; only fall back to Debian's.
if listing || ! command -v npm >/dev/null 2>&1; then install_packages nodejs npm; fi

# npm_ci_dir TOOL PACKAGE: installs tools/TOOL at the versions of its committed package-lock.json
# (npm ci) into build/deps/TOOL; reinstalled when the lock changes.
npm_ci_dir() {
  local src="$top/tools/$1" dir="$top/build/deps/$1"
  listing && return 0
  if [ -d "$dir/node_modules/$2" ] && cmp -s "$src/package-lock.json" "$dir/package-lock.json"; then
    return 0
  fi
  echo "setup: installing $2 into $dir (npm ci)"
  mkdir -p "$dir"
  cp "$src/package.json" "$src/package-lock.json" "$dir/"
  ( cd "$dir" && npm ci --no-audit --no-fund --loglevel=error --cache "$dir/.npm-cache" >/dev/null ) ||
    echo "setup: warning: npm ci of $2 failed; the tests that use it will fail" >&2
}
# The independent ULog reader of the logger compatibility tests, and the independent MAVLink
# implementation of the MAVLink tests and measurements.
npm_ci_dir ulog_reader @foxglove/ulog
npm_ci_dir mavlink_client node-mavlink

# Feature areas add their own set-up (DDS interop peers, cross toolchain, fuzzing, ...): each
# tools/setup.d/*.sh is sourced here and may use install_packages and apt_update_once.
for fragment in "$top"/tools/setup.d/*.sh; do
  [ -e "$fragment" ] || continue
  # shellcheck source=/dev/null
  source "$fragment"
done
