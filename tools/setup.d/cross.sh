# SPDX-License-Identifier: BSD-3-Clause
# Cross toolchain for the aarch64 companion board (sourced by tools/setup.sh).
#
# Installed only when wanted: in CI (CI=true, so `make test` also builds and tests the aarch64
# board under qemu), when the Makefile builds an aarch64 board (APFLIGHT_BOARD_ARCH=aarch64), or
# with APFLIGHT_CROSS=1. Everything comes from Debian:
#  - g++-aarch64-linux-gnu and qemu-user (the tests run under qemu-aarch64);
#  - the arm64 -dev packages the build links against, through multiarch beside the amd64 ones
#    (cyclonedds-dev:arm64 may upgrade libc6/libssl on the host to matching versions);
#  - packages that cannot be installed beside their amd64 versions are unpacked with dpkg-deb -x
#    into a build-local sysroot, build/deps_aarch64/sysroot, and linked statically from there:
#    libsundials-dev:arm64 (its Fortran/MPI dependencies conflict with the amd64 toolchain; we
#    link the static CVODE library) and libyaml-cpp-dev:arm64 (not Multi-Arch: same, so apt
#    would remove the amd64 one and break the host build).
# shellcheck shell=bash

cross_wanted() {
  [ "${CI:-}" = true ] || [ "${APFLIGHT_CROSS:-}" = 1 ] || [ "${APFLIGHT_BOARD_ARCH:-}" = aarch64 ]
}

# cross_unpack PKG...: downloads the arm64 .debs of PKG and unpacks them into the sysroot.
cross_unpack() {
  local tmp p
  tmp="$(mktemp -d)"
  chmod 777 "$tmp"  # apt's download sandbox user writes there
  for p in "$@"; do
    ( cd "$tmp" && { apt-get download -qq "$p:arm64" 2>/dev/null ||
                     { apt_update_once; apt-get download -qq "$p:arm64"; }; } )
  done
  mkdir -p "$cross_sysroot"
  for p in "$tmp"/*.deb; do dpkg-deb -x "$p" "$cross_sysroot"; done
  rm -rf "$tmp"
}

if cross_wanted && [ "${APFLIGHT_SETUP_LIST:-}" != 1 ]; then  # not listed: CI only
  cross_arm64_dev=(libgtest-dev:arm64 cyclonedds-dev:arm64)
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "setup: enabling the arm64 architecture (multiarch)"
    dpkg --add-architecture arm64
    apt_updated=0  # the package lists must be fetched again to include arm64
  fi
  install_packages g++-aarch64-linux-gnu qemu-user file "${cross_arm64_dev[@]}"

  cross_sysroot="$top/build/deps_aarch64/sysroot"
  cross_libdir="$cross_sysroot/usr/lib/aarch64-linux-gnu"
  if [ ! -f "$cross_libdir/libsundials_cvode.a" ] || [ ! -f "$cross_libdir/libyaml-cpp.a" ]; then
    echo "setup: unpacking libsundials-dev:arm64 and libyaml-cpp-dev:arm64 into $cross_sysroot"
    cross_unpack libsundials-dev libyaml-cpp-dev libyaml-cpp0.7
  fi
fi
