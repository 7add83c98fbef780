<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Several ECUs, discovery through the Fast DDS discovery server instead of
  announcements to every address of a plan: each process is a client of one
  server, which tells it who else is there. Needs the server running
  (suspension-discovery-server.service, or by hand):

    fast-discovery-server -i 0 -l 10.23.0.1 -p 11811

  From the ECU's environment (/etc/default/suspension):
    SUSPENSION_DDS_INTERFACE      the interface DDS uses here, by name or address
    SUSPENSION_DISCOVERY_SERVER   the server's address (default 10.23.0.1)
    SUSPENSION_DISCOVERY_PORT     its port (default 11811)

  The server's GUID prefix is the one `fast-discovery-server -i 0` takes
  (44.53.00.5f...: "DS" + id 0 + "_EPROSIMA"). Clients announce themselves to
  the server every 100 ms until it answers (docs/dds.md, "Discovery without leaking onto the network": about
  1 s to match with the default period, 0.7 s with 100 ms). UDPv4 only, nothing multicast; data flows directly
  between the clients once they know each other.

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
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>${SUSPENSION_DISCOVERY_SERVER:-10.23.0.1}</address>
                      <port>${SUSPENSION_DISCOVERY_PORT:-11811}</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>${SUSPENSION_DDS_INTERFACE}</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
