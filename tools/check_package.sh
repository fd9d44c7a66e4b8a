#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds a board's image with cpack and checks it: the Debian package's file list
# (dpkg-deb -c), architecture, control scripts and conffiles, the binary's architecture
# (`file`), the parameters and unit it ships, and that the tarball holds the same files.
#
# usage: check_package.sh BUILD_DIR DEB_ARCH BOARD_ARCH DDS_CONFIG_DIR
set -euo pipefail
build="$1" deb_arch="$2" board_arch="$3" dds_dir="$4"
fail() { echo "check_package: $*" >&2; exit 1; }

cd "$build"
rm -f apflight_*.deb apflight-*.tar.gz
cpack -G "DEB;TGZ" >cpack.log 2>&1 || { cat cpack.log >&2; fail "cpack failed"; }
deb="$(ls apflight_*_"$deb_arch".deb 2>/dev/null | head -1)"
tgz="$(ls apflight-*.tar.gz 2>/dev/null | head -1)"
[ -n "$deb" ] || fail "no apflight_*_$deb_arch.deb"
[ -n "$tgz" ] || fail "no tarball"

echo "== dpkg-deb -c $deb"
listing="$(dpkg-deb -c "$deb")"
echo "$listing"
files="$(echo "$listing" | awk '{print $NF}' | grep -v '/$' | sed 's|^\./||' | sort)"
expected=(usr/bin/apflight etc/apflight/params.yaml lib/systemd/system/apflight.service)
if [ -d "$dds_dir" ]; then
  while IFS= read -r f; do expected+=("etc/apflight/dds/$f"); done < <(cd "$dds_dir" && find . -type f | sed 's|^\./||')
fi
for f in "${expected[@]}"; do
  echo "$files" | grep -qx "$f" || fail "$deb lacks $f"
done
[ "$(echo "$files" | wc -l)" -eq "${#expected[@]}" ] || fail "$deb holds files beyond: ${expected[*]}"

[ "$(dpkg-deb -f "$deb" Architecture)" = "$deb_arch" ] || fail "Architecture is not $deb_arch"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
dpkg-deb -e "$deb" "$tmp/control"
grep -qx /etc/apflight/params.yaml "$tmp/control/conffiles" || fail "params.yaml is not a conffile"
grep -q "systemctl enable apflight.service" "$tmp/control/postinst" || fail "postinst does not enable the unit"

dpkg-deb -x "$deb" "$tmp/root"
kind="$(file -b "$tmp/root/usr/bin/apflight")"
echo "== file usr/bin/apflight: $kind"
case "$board_arch" in
  aarch64) echo "$kind" | grep -q "ARM aarch64" || fail "apflight is not an aarch64 binary" ;;
  x86_64) echo "$kind" | grep -q "x86-64" || fail "apflight is not an x86-64 binary" ;;
  *) fail "unknown board architecture $board_arch" ;;
esac
unit="$tmp/root/lib/systemd/system/apflight.service"
grep -q "^ExecStart=/usr/bin/apflight --params /etc/apflight/params.yaml" "$unit" || fail "unit does not start apflight with the board parameters"
grep -q "^LimitRTPRIO=" "$unit" || fail "unit does not permit real-time priority"
grep -q "^WantedBy=multi-user.target" "$unit" || fail "unit is not started at boot"

tar_files="$(tar -tzf "$tgz" | grep -v '/$' | sed 's|^\./||' | sort)"
[ "$tar_files" = "$files" ] || fail "the tarball and the Debian package differ"
echo "check_package: $deb and $tgz OK"
