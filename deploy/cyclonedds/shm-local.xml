<?xml version="1.0" encoding="UTF-8"?>
<!--
  pilcfd: loopback.xml with Cyclone's shared-memory transport (iceoryx) on,
  opt in, for processes on one host (the sim and the bridge of the local
  topology): point CYCLONEDDS_URI at this file (file:///path/to/shm-local.xml)
  in each process, with the iceoryx RouDi daemon running on the host first:
    iox-roudi -c deploy/cyclonedds/roudi.toml
  (Debian's package iceoryx; deploy/install-deps.sh). A process started with
  this file and no RouDi running waits 60 s for one ("RouDi not found -
  waiting ...") and then aborts (SIGABRT: iceoryx's registration timeout),
  so start RouDi first. Between two processes on the host that both have it
  on, a sample goes through shared memory (serialized into a RouDi chunk;
  no socket, no kernel copy, no fragments, no acknowledgements); to a
  process elsewhere, or one without it, over UDP as loopback.xml does. The
  RotorSources, FlowSamples and other topics' QoS (keep-last history,
  volatile or transient-local durability, the default partition) qualify.
  Not for runs that must fly the same each time: a sample written right
  after discovery, before the shared-memory connection is set up through
  RouDi, can be lost (seen once in 12 lockstep runs: the first
  RotorSources). Figures: docs/deploy.md, "The bridge's own cost".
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
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="2MB"/>
      <Watermarks>
        <WhcHigh>4MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
