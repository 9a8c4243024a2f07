<?xml version="1.0" encoding="UTF-8"?>
<!--
  pilcfd: Cyclone DDS configuration for a whole topology on one machine.

  This is the same configuration the programs embed and use when
  CYCLONEDDS_URI is not set (net/src/domain_config.cpp holds the embedded
  copy; a test checks that the two are identical). Point CYCLONEDDS_URI at
  this file (file:///path/to/loopback.xml) to start from it and edit.

  The loopback interface has no multicast, so discovery is unicast: every
  participant probes the ports of participant indices 0..MaxAutoParticipantIndex
  on 127.0.0.1. The limit is well above the ten or more processes of a local
  topology (sim, bridge, monitor, cockpit, tools, tests).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Loopback carries 64 kB datagrams: large RotorSources samples go in
           few fragments instead of hundreds. -->
      <MaxMessageSize>65000B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="2MB"/>
      <Watermarks>
        <WhcHigh>4MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
