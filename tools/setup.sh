#!/usr/bin/env bash
# Installs what apflight needs on Debian 12. Idempotent: when everything is
# present it only runs a few dpkg queries (well under a second).
#
# SUNDIALS: Debian's libsundials-dev depends on MPI, PETSc, hypre and gfortran
# (~570 MB). We only need CVODE + the serial N_Vector, both shipped as static
# libraries inside the libsundials-dev .deb itself, so we download that one
# package and unpack it into a project-local sysroot (build/deps/sundials).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  cmake ninja-build g++ pkg-config python3 git
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libfmt-dev
  python3-kconfiglib python3-matplotlib python3-numpy python3-yaml
  clang-format
)

apt_updated=0
apt_update_once() {
  if [ "$apt_updated" = 0 ]; then
    apt-get update -qq
    apt_updated=1
  fi
}

# install_packages PKG...: installs the Debian packages among PKG that are missing.
install_packages() {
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

install_packages "${packages[@]}"
# Node.js/npm: the machine image may ship its own; only fall back to Debian's.
command -v npm >/dev/null 2>&1 || install_packages nodejs npm

# Project-local SUNDIALS sysroot.
sundials_root="$top/build/deps/sundials"
if [ ! -f "$sundials_root/usr/lib/x86_64-linux-gnu/libsundials_cvode.a" ]; then
  echo "setup: unpacking libsundials-dev into $sundials_root"
  tmp="$(mktemp -d)"
  chmod 777 "$tmp"
  ( cd "$tmp" && { apt-get download -qq libsundials-dev 2>/dev/null || { apt_update_once; apt-get download -qq libsundials-dev; }; } )
  mkdir -p "$sundials_root"
  dpkg-deb -x "$tmp"/libsundials-dev_*.deb "$sundials_root"
  rm -rf "$tmp"
fi

# npm_install_dir TOOL PACKAGE: installs tools/TOOL/package.json (and its lock file) into
# build/deps/TOOL unless PACKAGE is already there.
npm_install_dir() {
  local dir="$top/build/deps/$1"
  [ -d "$dir/node_modules/$2" ] && return 0
  echo "setup: installing $2 into $dir"
  mkdir -p "$dir"
  cp "$top/tools/$1/package.json" "$dir/"
  [ -f "$top/tools/$1/package-lock.json" ] && cp "$top/tools/$1/package-lock.json" "$dir/"
  ( cd "$dir" && npm install --no-audit --no-fund --loglevel=error --cache "$dir/.npm-cache" >/dev/null ) ||
    echo "setup: warning: npm install of $2 failed; the tests that use it will fail" >&2
}
# The independent ULog reader used by the logger compatibility test, and the independent
# MAVLink implementation of the MAVLink tests and measurements.
npm_install_dir ulog_reader @foxglove/ulog
npm_install_dir mavlink_client node-mavlink

# Feature areas add their own set-up (DDS interop peers, cross toolchain, fuzzing, ...): each
# tools/setup.d/*.sh is sourced here and may use install_packages and apt_update_once.
for fragment in "$top"/tools/setup.d/*.sh; do
  [ -e "$fragment" ] || continue
  # shellcheck source=/dev/null
  source "$fragment"
done
