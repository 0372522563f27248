<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for tests, benchmarks and the demo: traffic stays
     on the loopback interface, so runs on this machine never reach the
     network and never see another machine's participants. Each run also picks
     its own domain id (\-\-domain N), so parallel runs do not see each other.
     Select it with CYCLONEDDS_URI=file://$PWD/config/dds/loopback.xml.
     The loopback interface has no multicast: discovery is unicast to the
     local peer at the well-known per-participant-index ports. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Probe this many participant indices on the peer: enough for the
           controller, several host tools and ddsperf in one domain. -->
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
