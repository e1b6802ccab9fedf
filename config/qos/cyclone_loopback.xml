<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration of a peer of the stack on this host (the
  interop tests, or any Cyclone agent or simulator: docs/simulator-contract.md), the
  counterpart of the daf_loopback participant profile of config/qos/daf_qos.xml:
  UDP on 127.0.0.1 only, no multicast (lo has none), unicast discovery.

  Ports are the RTPS defaults on both sides, so they meet without configuration:
    discovery (metatraffic) unicast  7400 + 250*domain + 10 + 2*index
    user data unicast                7400 + 250*domain + 11 + 2*index
  Cyclone takes the first free participant index (ParticipantIndex auto) and
  sends SPDP to the discovery ports of indexes 0..MaxAutoParticipantIndex-1 of
  the peer (0.10 behaviour, seen in its config trace: 40 ports for 40); Fast
  DDS sends to indexes 0..39 (maxInitialPeersRange 40) and moves its own port
  on by 2 (one index) while a port is taken, so both find each other as long
  as a domain has fewer than 40 participants on this host.

  Set with CYCLONEDDS_URI=file://<this file>. For discovery traces append e.g.
    ,<Tracing><Category>discovery</Category><OutputFile>cdds.log</OutputFile></Tracing>
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
