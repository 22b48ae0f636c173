<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on 127.0.0.1 only: unicast discovery over the loopback interface, up to 100
     participants on the host. swarmmap uses this configuration (built in) unless
     CYCLONEDDS_URI or the server's dds.config_uri name another. Use it for ROS 2 on the same
     machine too: export CYCLONEDDS_URI=file://$PWD/configs/cyclonedds-loopback.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
