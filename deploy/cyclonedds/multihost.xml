<?xml version="1.0" encoding="UTF-8"?>
<!--
  pilcfd: Cyclone DDS configuration template for a lab of several hosts
  (flight-dynamics host, cockpit / image-generator hosts, the CFD bridge node).

  Copy it, fill in the three marked places, and start every process with
    CYCLONEDDS_URI=file:///etc/pilcfd/multihost.xml
  The programs check that the file exists and that Cyclone accepts it before
  doing any work; a broken file is reported by name.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- (1) The lab-network interface of THIS host, by name or address. -->
        <NetworkInterface name="eth0"/>
      </Interfaces>
      <!-- Most lab switches pass multicast; if yours does not, set false and
           rely on the peer list below. -->
      <AllowMulticast>spdp</AllowMulticast>
      <!-- Ethernet MTU 1500: keep UDP datagrams below it unless the lab uses
           jumbo frames (then MaxMessageSize 8900B is a good value). -->
      <MaxMessageSize>1400B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <!-- (2) Every host of the topology, this one included. -->
        <Peer address="fdm-host.lab"/>
        <Peer address="cockpit-1.lab"/>
        <Peer address="cfd-bridge.lab"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- (3) Large RotorSources / FlowSamples bursts: ask the kernel for big
           socket buffers (raise net.core.rmem_max to allow it). -->
      <SocketReceiveBufferSize min="8MB"/>
      <Watermarks>
        <WhcHigh>8MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
