<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Default profile: one host. Shared memory plus UDPv4 restricted to
  127.0.0.1, discovery by unicast to localhost only. Nothing is ever sent out
  of a real interface, even when a process is started by hand on a laptop
  (../shared/FASTDDS-NOTES.md: "Discovery without leaking onto the network").
  maxInitialPeersRange 32 covers six corners, the supervisor, the simulator,
  monitors and test tools (an address-only initial peer reaches participant
  ids 0-3 only by default).
  Participant lease 1 s, announced every 250 ms: a killed process is noticed
  within about a second even without the per-topic deadlines.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>suspension_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>suspension_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="suspension" is_default_profile="true">
      <rtps>
        <name>suspension</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>suspension_shm</transport_id>
          <transport_id>suspension_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>1</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
