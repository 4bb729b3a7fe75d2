<?xml version="1.0" encoding="UTF-8"?>
<!-- Distributed mode on one host, for tests: loopback only, unicast discovery, no multicast.
     Use: CYCLONEDDS_URI=file://$PWD/config/dds/cyclonedds-loopback.xml interceptor master ...
     (each command also takes --dds-config FILE and --domain N). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- the default (9) is too few for a simulator, a master, agents and a test on one host -->
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- a killed process's endpoints go within 2 s, not the default 10 -->
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- a receiver asks for a lost sample at once on the heartbeat that shows it missing, not
           100 ms later: the lockstep waits for it (DistributedTest.WithThirtyPercentLoss...) -->
      <NackDelay>0ms</NackDelay>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
