<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Secured ECU profile: ecus.xml (one process or a few per ECU, UDPv4 on
  the ECU's vehicle-network interface, unicast discovery to the address
  plan written there; SUSPENSION_DDS_INTERFACE names the interface) with
  the DDS Security builtin plugins exactly as secure.xml has them: the
  identity of each program in ${SUSPENSION_SECURITY_DIR}/${SUSPENSION_IDENTITY}
  (docs/security.md). An ECU needs the CAs' certificates, governance.p7s
  and the folders of the identities that run on it, nothing else.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>suspension_udp_vehicle_network_secure</transport_id>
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
          <transport_id>suspension_udp_vehicle_network_secure</transport_id>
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
