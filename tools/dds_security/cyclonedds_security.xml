<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for one participant (generated from tools/dds_security by make_test_pki.sh). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="@PLUGINS@/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:@DIR@/ca.pem</IdentityCA>
        <IdentityCertificate>file:@DIR@/@NAME@.pem</IdentityCertificate>
        <PrivateKey>file:@DIR@/@NAME@.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="@PLUGINS@/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:@DIR@/ca.pem</PermissionsCA>
        <Governance>file:@DIR@/governance.p7s</Governance>
        <Permissions>file:@DIR@/@NAME@_permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="@PLUGINS@/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
