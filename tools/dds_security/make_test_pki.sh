#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Test PKI for DDS Security on the offboard link (SITL and tests only):
#   make_test_pki.sh OUTDIR [VEHICLE_NS] [GCS_NAME]
# Makes one CA (identity and permissions CA at once), an identity certificate per participant,
# the governance document (fmu/in topics: authenticated, access-controlled, encrypted; telemetry
# open to anyone), one permissions document per participant (vehicle: subscribes fmu/in,
# publishes fmu/out; ground station: publishes fmu/in, reads everything), all signed (S/MIME),
# and a Cyclone DDS configuration fragment per participant (OUTDIR/<name>.xml), to be combined
# with the loopback one:
#   CYCLONEDDS_URI="file://$PWD/config/dds/cyclonedds_loopback.xml,file://OUTDIR/vehicle1.xml"
# For a real fleet: keep the CA key offline, one identity per vehicle and per ground station,
# permissions listing only that vehicle's namespace, and validity periods that expire.
set -euo pipefail
out="$1"
vehicle="${2:-vehicle1}"
gcs="${3:-gcs1}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
plugins="/usr/lib/$(uname -m)-linux-gnu/libddsc0debian"  # Debian's cyclonedds packages
[ -f "$plugins/libdds_security_auth.so" ] || { echo "make_test_pki: Cyclone DDS security plugins not found" >&2; exit 1; }
mkdir -p "$out"
cd "$out"
openssl req -x509 -newkey rsa:2048 -nodes -days 3650 -subj "/C=NL/O=apflight/CN=apflight test CA" \
  -keyout ca.key -out ca.pem 2>/dev/null
for name in "$vehicle" "$gcs"; do
  openssl req -newkey rsa:2048 -nodes -subj "/C=NL/O=apflight/CN=$name" -keyout "$name.key" \
    -out "$name.csr" 2>/dev/null
  openssl x509 -req -in "$name.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days 3650 \
    -out "$name.pem" 2>/dev/null
done
sed -e "s/@VEHICLE@/$vehicle/g" "$here/governance.xml" > governance.xml
openssl smime -sign -in governance.xml -text -out governance.p7s -signer ca.pem -inkey ca.key
sign_permissions() {  # name publish subscribe
  sed -e "s/@NAME@/$1/g" -e "s#@PUBLISH@#$2#g" -e "s#@SUBSCRIBE@#$3#g" "$here/permissions.xml" \
    > "$1_permissions.xml"
  openssl smime -sign -in "$1_permissions.xml" -text -out "$1_permissions.p7s" -signer ca.pem \
    -inkey ca.key
}
sign_permissions "$vehicle" "rt/$vehicle/fmu/out/*" "rt/$vehicle/fmu/in/*"
sign_permissions "$gcs" "rt/$vehicle/fmu/in/*" "*"
for name in "$vehicle" "$gcs"; do
  sed -e "s#@DIR@#$PWD#g" -e "s#@NAME@#$name#g" -e "s#@PLUGINS@#$plugins#g" \
    "$here/cyclonedds_security.xml" > "$name.xml"
done
echo "make_test_pki: $out: CA, $vehicle and $gcs identities, governance, permissions, configs"
