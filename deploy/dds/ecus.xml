<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Several ECUs on one vehicle network: one process (or a few) per ECU, UDPv4
  on the ECU's vehicle-network interface only, discovery by unicast to the
  vehicle's address plan. One file for every ECU: what differs per ECU comes
  from its environment (/etc/default/suspension for the systemd units):

    SUSPENSION_DDS_INTERFACE   the interface DDS uses here, by name (eth1)
                               or by its IPv4 address (10.23.0.11)

  The address plan (edit initialPeersList for another network):
    10.23.0.1        supervisor ECU (also runs the discovery server, discovery.xml)
    10.23.0.2        vehicle gateway: sensors and actuators, other domains' VehicleMotion
    10.23.0.3        diagnosis tool (suspension-monitor)
    10.23.0.11-16    corner ECUs (FL FR RL RR, and ML MR on a six-wheeler)

  Each address is asked for participant ids 0-3 (maxInitialPeersRange 4):
  up to four processes per ECU. No shared memory: across ECUs it cannot
  work, and Fast DDS would offer it to a peer it believes on the same host.
  Nothing is multicast (a metatraffic unicast locator is given), so
  discovery never reaches a network the plan does not name.
  Participant lease 3 s, announced every 500 ms: with 1 s (local.xml's) the
  lease ran out now and then in the emulated ECUs on this loaded 2-core
  machine (the participant dropped and re-found, its samples in between
  lost). A dead corner is found by its per-instance deadlines (10 state
  periods) long before; the lease is the backstop.

  Loopback is whitelisted too, for processes on one ECU: without it the
  supervisor never met the discovery server on its own ECU (tools/multi-ecu;
  Fast DDS reaches a peer at one of the host's own addresses through
  127.0.0.1).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>suspension_udp_vehicle_network</transport_id>
        <type>UDPv4</type>
        <!-- 4 MB per receiving socket (the kernel caps it at
             net.core.rmem_max: deploy/sysctl/90-suspension.conf). With the
             default 208 kB, a flood of 22 kHz on one corner's samples
             overflowed its socket in a host stall: 196 datagrams dropped in
             one run, real samples among them; none with 4 MB (docs/dds.md,
             "Receive buffers"). -->
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>4</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>${SUSPENSION_DDS_INTERFACE}</address>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="suspension" is_default_profile="true">
      <rtps>
        <name>suspension</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>suspension_udp_vehicle_network</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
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
                <address>${SUSPENSION_DDS_INTERFACE}</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>10.23.0.1</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.2</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.3</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.11</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.12</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.13</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.14</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.15</address></udpv4></locator>
            <locator><udpv4><address>10.23.0.16</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
