<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for tests and SITL: loopback only, no multicast. Discovery is unicast to the
     well-known RTPS ports of participant indices 0..19 on 127.0.0.1, so up to 20 processes on
     one domain find each other. Select it with
       CYCLONEDDS_URI=file://$PWD/config/dds/cyclonedds_loopback.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
