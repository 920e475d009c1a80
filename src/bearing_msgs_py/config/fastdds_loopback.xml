<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile the bearing nodes load unless the deployment sets its own
  (FASTRTPS_DEFAULT_PROFILES_FILE / FASTDDS_DEFAULT_PROFILES_FILE): every transport on
  loopback, as ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, and what one reliable message per
  sample at 24 kHz needs (docs/dds_profile.md has the measurements):

  * a deep shared-memory port queue: the default 512 messages are 21 ms at 24 kHz; a
    reader that stalls longer overflows it and every lost message is repaired
    (65536 slots: 2.7 s at 24 kHz);
  * writers that grow their lists of samples not yet acknowledged in steps of 512
    (extra_samples; the default 1): Fast DDS keeps one such list per matched reader and
    grows it by extra_samples entries, copying it whole, each time it is full. With
    steps of 1, every sample published while a reader was behind copied the whole list
    (tens of thousands of entries at 24 kHz), the writer fell behind the clock, the list
    kept growing, and it never recovered from a reader stalled for 0.4 s;
  * writers that ask for acknowledgements every 100 ms instead of every 3 s: at 24 kHz,
    3 s are 72000 samples, more than the sample topic's depth (50000), so the history
    filled with unacknowledged samples, each publish paid for evicting one, and the
    simulator fell behind the clock for good;
  * participants that drop a peer silent for 4 s (lease 4 s, announced every 1 s; the
    defaults 20 s and 3 s): until a crashed reader's lease runs out, every sample sent to
    it re-creates its dead shared-memory port (0.5-4 ms each), so a 24 kHz writer
    fell 20 s behind the clock, and a reader restarted in that time on the same port
    could stay deaf.

  The segment (a writer's buffers) holds what the queues reference: about 200 bytes per
  queued sample message.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>bearing_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
      <port_queue_capacity>65536</port_queue_capacity>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>bearing_udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <!-- participants (processes) one host discovers, as rmw_fastrtps's LOCALHOST range -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="bearing_loopback" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>4</sec><nanosec>0</nanosec></leaseDuration>
          <leaseAnnouncement><sec>1</sec><nanosec>0</nanosec></leaseAnnouncement>
        </discovery_config>
        <!-- a unicast locator and no multicast one: no multicast discovery -->
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>bearing_shm</transport_id>
        <transport_id>bearing_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
  <data_writer profile_name="bearing_writer" is_default_profile="true">
    <topic>
      <resourceLimitsQos>
        <extra_samples>512</extra_samples>
      </resourceLimitsQos>
    </topic>
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>100000000</nanosec>
      </heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
