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
    <!-- Loss repair (issue 15 item 6, docs/decisions/dds-001-qos-and-loopback.md): when a
         ControlInput flood saturates Keel's receive thread the socket drops datagrams, and
         a reliable panel's lost sample holds back its later ones until resent. Prompt NACKs
         and writer heartbeats repair it in tens of milliseconds, not Cyclone's default
         hundreds (three flooders, two CPU hogs: a panel's longest silence 272-352 ms with
         these, 614-792 ms without). No larger socket buffer: a deeper queue behind a
         saturated receive thread is latency (420 ms with these and 8 MB). -->
    <Internal>
      <NackDelay>5ms</NackDelay>
      <AutoReschedNackDelay>50ms</AutoReschedNackDelay>
      <HeartbeatInterval min="5ms" minsched="10ms" max="100ms">20ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
