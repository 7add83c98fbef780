<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Secured profile, one host: local.xml (UDPv4 on 127.0.0.1, unicast
  discovery, 4 MB receive buffers) with the DDS Security builtin plugins
  (docs/security.md):
    PKI-DH authentication: only participants with an identity certificate
      of the vehicle's identity CA join;
    Access-Permissions: each participant may read and write only what its
      signed permissions grant (by role, and by corner for the per-corner
      topics), under the signed governance;
    AES-GCM-GMAC: discovery and liveliness encrypted, every suspension
      topic's submessages signed.
  The key material comes from tools/pki (its options: docs/security.md),
  never from the repository:
    SUSPENSION_SECURITY_DIR  DIR, an absolute path
    SUSPENSION_IDENTITY      the identity's folder in DIR; each program
                             sets it itself from its role (corner-FL,
                             supervisor, vehicle, monitor, recorder),
                             the environment only for other programs
                             (other-domain).
  Each program checks these files before Fast DDS reads them and refuses
  to start naming the file and what is wrong with it.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>suspension_udp_loopback_secure</transport_id>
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
          <transport_id>suspension_udp_loopback_secure</transport_id>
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
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file://${SUSPENSION_SECURITY_DIR}/identity_ca.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file://${SUSPENSION_SECURITY_DIR}/${SUSPENSION_IDENTITY}/cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file://${SUSPENSION_SECURITY_DIR}/${SUSPENSION_IDENTITY}/key.pem</value>
            </property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file://${SUSPENSION_SECURITY_DIR}/permissions_ca.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file://${SUSPENSION_SECURITY_DIR}/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file://${SUSPENSION_SECURITY_DIR}/${SUSPENSION_IDENTITY}/permissions.p7s</value>
            </property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
