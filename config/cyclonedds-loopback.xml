<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS confined to loopback: no multicast, one peer (this host).
     make run, make test and .ci/run export CYCLONEDDS_URI=file://.../config/cyclonedds-loopback.xml.
     Cyclone's default configuration would multicast on the machine's real interface. -->
<CycloneDDS xmlns="https://cdds.io/config" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1" />
      </Peers>
    </Discovery>
    <!-- Loss repair (issue 15 item 6): under a ControlInput flood the receive socket
         overflows and a reliable panel's lost sample holds back its later ones until it
         is resent. Cyclone's defaults (NACK after 100 ms, re-NACK after 1 s, writer
         heartbeats backing off) left a panel's heartbeats 1.1-1.4 s late: the helm fell
         to the autohelm. A bigger socket buffer and prompt NACKs/heartbeats: 0.76-0.82 s. -->
    <Internal>
      <SocketReceiveBufferSize min="8MB" />
      <NackDelay>5ms</NackDelay>
      <AutoReschedNackDelay>50ms</AutoReschedNackDelay>
      <HeartbeatInterval min="5ms" minsched="10ms" max="100ms">20ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
