<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Default profile: one host. UDPv4 restricted to 127.0.0.1, discovery by
  unicast to localhost only. Nothing is ever sent out of a real interface,
  even when a process is started by hand on a laptop
  (docs/dds.md, "Discovery without leaking onto the network").
  maxInitialPeersRange 32 covers six corners, the supervisor, the simulator,
  monitors and test tools (an address-only initial peer reaches participant
  ids 0-3 only by default).
  Participant lease 3 s, announced every 250 ms (any message from a peer
  renews it). A killed process is found by the per-topic deadlines long
  before; the lease is the backstop, long enough that a process the host
  holds for a second is not dropped: a peer that dropped a participant on
  its side alone and found it again did not match its endpoints again
  (docs/dds.md, "Participant lease").

  No shared-memory transport, on purpose. Fast DDS 2.9 guards each shared-
  memory port with a process-shared mutex that is not robust: a process
  killed while it holds one (its own port's, as its listener takes a
  message, or a peer's, as it pushes) leaves it locked, and every later
  push into that port waits 1 s for the lock and fails, stalling the
  writer. A corner killed at that instant stalled the loop: the supervisor
  lost all four corners at once, and in the run left going the vehicle did
  not recover (reproduced: a corner made to SIGKILL itself right after
  taking such a lock: 3 of 4 such kills; the fourth held its own memory
  segment's lock, not a port's, and changed nothing; a clean-clone CI run
  lost all four corners for a second the same way). Measured over the real
  loop (tools/bench/distributed-loop, 30 s, two runs each): sensor to
  command p50 245-263 us over UDP against 283-285 us with shared memory,
  p99 484-571 against 520-549 us, 99.53-99.54 % against 99.60-99.81 % in
  the period (the host floor varied 0.15-1.68 % meanwhile), a corner
  process 11-14 % of a core against 15 %.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>suspension_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- 4 MB per receiving socket (the kernel caps it at
             net.core.rmem_max: deploy/sysctl/90-suspension.conf). With the
             default 208 kB, a flood of 22 kHz on one corner's samples
             overflowed its socket in a host stall: 196 datagrams dropped in
             one run, real samples among them; none with 4 MB (docs/dds.md,
             "Receive buffers"). -->
        <receiveBufferSize>4194304</receiveBufferSize>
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
          <transport_id>suspension_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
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
