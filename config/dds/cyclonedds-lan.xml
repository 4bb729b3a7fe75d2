<?xml version="1.0" encoding="UTF-8"?>
<!-- Distributed mode on a LAN (the vehicles' companion computers and a ground station): SPDP
     discovery by multicast on the interface that reaches the others. Set the interface to
     yours (an address or a name such as wlan0). The autonomy's own timeouts (heartbeat 3 s at
     the master, 2 s at an agent) sit above the liveliness lease of the heartbeats (0.5 s). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" priority="default" multicast="default"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <LeaseDuration>5s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- a lossy radio link: resend often, do not stall a best-effort state stream -->
      <HeartbeatInterval>100ms</HeartbeatInterval>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
