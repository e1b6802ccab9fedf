<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS and transport profiles of the stack (Fast DDS 2.9 XML). Every process
  loads this file, so every participant has the same transports: a Fast DDS
  2.9.1 bug breaks matching when only some participants whitelist loopback.

  Participants:  daf_loopback (default: UDP on 127.0.0.1 + shared memory)
                 daf_udp      (UDP on 127.0.0.1 only: what a capture on lo sees)
                 daf_lan      (UDP on every interface + shared memory)
                 daf_lan_udp  (UDP on every interface only)
  Endpoints (use the name without _writer/_reader in code):
    stream   sensor streams (frames, poses, maps): reliable, volatile,
             KEEP_ALL; the writer keeps at most 16 samples unacknowledged
             (the Publisher waits for acknowledgments, see publisher.hpp) and
             a reader buffers up to 64 untaken samples, so a slow reader
             applies back-pressure instead of losing data
    latched  state a late joiner must get (episode start, audio, health):
             reliable, transient-local, last sample kept
    command  commands and events (actions, episode status): reliable,
             volatile, KEEP_ALL
    sensor   best effort, last sample only, for lossy live views
    frames   (in code, endpoint.cpp) latched with Fast DDS data-sharing, for
             RGB-D frames between processes whose NodeOptions::frame_bytes
             bounds them; every other profile has data-sharing off
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <library_settings>
      <intraprocess_delivery>OFF</intraprocess_delivery>
    </library_settings>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>daf_shm</transport_id>
        <type>SHM</type>
        <!-- 1 MB frames with a 16-deep history must fit: 512 KiB default is too small. -->
        <segment_size>33554432</segment_size>
        <port_queue_capacity>1024</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>daf_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>40</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>daf_udp_lan</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>40</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="daf_loopback">
      <rtps>
        <builtin>
          <!-- Announce every second, not every 3 s: a process whose first
               announcements were missed (the stack starts all at once) is
               otherwise found up to 3 s late, which is episodes late. -->
          <discovery_config>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <!-- Unicast discovery on loopback: lo carries no multicast. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>daf_shm</transport_id>
          <transport_id>daf_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Loopback UDP only, no shared memory: every byte crosses the loopback
         interface, where a packet capture sees it (the DDS-Security test). -->
    <participant profile_name="daf_udp">
      <rtps>
        <builtin>
          <!-- Announce every second, not every 3 s: a process whose first
               announcements were missed (the stack starts all at once) is
               otherwise found up to 3 s late, which is episodes late. -->
          <discovery_config>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>daf_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- UDP on every interface only: hosts that share /dev/shm but not a
         network (namespaces, containers) must not try shared memory. -->
    <participant profile_name="daf_lan_udp">
      <rtps>
        <userTransports>
          <transport_id>daf_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="daf_lan">
      <rtps>
        <userTransports>
          <transport_id>daf_shm</transport_id>
          <transport_id>daf_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <data_writer profile_name="stream_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>10</sec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>
        <!-- Fast heartbeats while samples are unacknowledged: the Publisher's
             flow control waits for acknowledgments, which answer heartbeats. -->
        <heartbeatPeriod><sec>0</sec><nanosec>1000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="stream_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
          <times>
        <!-- Answer heartbeats at once (default 5 ms): the Publisher's flow
             control waits for these acknowledgments. -->
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <data_writer profile_name="latched_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- A late joiner that missed the first heartbeat (it had not yet
           discovered the writer) gets the latched sample at the next one:
           3 s by default, longer than a short episode. Alone this did not
           cure the late modular predictor (the 1 s announcement above did;
           docs/reliability.md has both runs); it bounds this one wait. -->
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <!-- A latched reader keeps 8, not 1: with depth 1 a second writer's sample
         (a hostile or confused publisher) arriving before the reader took the
         real one replaced it for good, and the agent stalled (test_hostile_input).
         Components take them all; their EpisodeSlots keep the right one. -->
    <data_reader profile_name="latched_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- dafctl record on a latched topic: the writer's kept sample, then
         every later one; a recorder keeps all, where a latched reader keeps 1. -->
    <data_reader profile_name="record_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="command_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>10</sec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <!-- Fast heartbeats while samples are unacknowledged: the Publisher's
             flow control waits for acknowledgments, which answer heartbeats. -->
        <heartbeatPeriod><sec>0</sec><nanosec>1000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="command_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
          <times>
        <!-- Answer heartbeats at once (default 5 ms): the Publisher's flow
             control waits for these acknowledgments. -->
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <data_writer profile_name="sensor_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="sensor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
