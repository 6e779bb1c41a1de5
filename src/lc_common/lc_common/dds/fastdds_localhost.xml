<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile shipped with lc_highway: every socket on 127.0.0.1, plus shared
  memory between processes on this host; no multicast, no other interface.
  Used by bringup/run_highway.py, every lc_* node started on its own, and the tests,
  through FASTRTPS_DEFAULT_PROFILES_FILE (lc_common.rosnode.ros_environment).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>lc_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lc_localhost_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>lc_shm</transport_id>
          <transport_id>lc_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <!-- A participant announces itself to the initial peers 5 times in its first 0.5 s by default,
               then every 3 s: one started before the others finished starting was found only at its
               3 s announcement (a run's start took 5 s, 3 of them waiting).  40 announcements 0.1 s apart
               cover the graph's start-up; discovered participants are then announced to as before. -->
          <discovery_config>
            <initialAnnouncements>
              <count>40</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
    <!-- Reliable writers announce what they have every 50 ms instead of every 3 s, so a
         sample lost in a full socket or shared-memory buffer is repaired long before the
         writer's history (1000 samples) moves on, even at 20x real time. -->
    <data_writer profile_name="lc_default_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
