<?xml version="1.0" encoding="UTF-8"?>
<!--
  wmr-hil DDS profiles for a fleet on one host (sessions/fleet-*.yaml): config/dds/loopback.xml
  with 4 MiB UDP socket buffers (sendBufferSize, receiveBufferSize), and nothing else
  (tools/check_fleet_profile.py, a unit test, checks that). Why: in a fleet every reader hears
  every robot's writers; with the system's default 208 KiB receive buffer the recorder's socket of
  a 3-robot lockstep session filled on the loaded 2-core VM (66 807 datagrams dropped in 7 s, seen
  with `ss -uampn`), the repairs fed the overflow and a lockstep write blocked past its 2 s. With
  4 MiB (net.core.rmem_max here) the same session runs. Until loopback.xml has the two lines.

  What follows is loopback.xml's own text:
  wmr-hil DDS profiles, loopback only (UDPv4 on 127.0.0.1) - the shipped default.

  Loaded by wmr::dds::LoadProfiles() unless an explicit file (ParticipantOptions::profiles_file,
  which a process fills from its config or command line) or FASTRTPS_DEFAULT_PROFILES_FILE names
  another one. Every participant the project creates uses the participant profile
  "wmr_participant" below (or, in a user's own file, that file's default participant profile).
  The endpoint profiles are named wmr_<topic>[_lockstep]_{writer,reader}; idl/README.md has the
  table of topics and their QoS.

  Fast DDS 2.9.1 facts this file relies on:
  - useBuiltinTransports=false removes the built-in UDPv4 (every interface) and SHM transports,
    leaving only the user transport below.
  - A single UDPv4 transport with interfaceWhiteList 127.0.0.1 opens its sockets on 127.0.0.1
    only, so nothing can be sent or received on another interface.
  - Discovery is unicast to 127.0.0.1: initialPeersList names 127.0.0.1 (Fast DDS expands it to
    the unicast ports of participant ids 0..maxInitialPeersRange-1; 32 allows 32 participants per
    domain on this host: wmr-hil counts a session's participants and refuses one over this
    limit, launcher/README.md "How many participants a host holds"; raise it here in a copy of
    this file, or use a Discovery Server, docs/TWO-HOSTS.md) and metatrafficUnicastLocatorList pins the participant's own discovery
    locator. metatrafficMulticastLocatorList is left EMPTY on purpose: when a unicast metatraffic
    locator is given, 2.9.1 adds no multicast locator (verified by
    LoopbackTest.ParticipantQosIsLoopbackOnly and .UdpSocketsAreBoundToLoopbackOnly in
    services/dds/test/loopback_test.cpp; with the multicast list left to Fast DDS's default
    the process holds a socket bound to 239.255.0.1), so no 239.255.0.1 traffic exists.
  - Every endpoint profile names its resource limits: max_instances 128 (Fast DDS's default is 10
    instances per endpoint, and every topic is keyed by robot_id, wmr/health by robot and
    process, so in a fleet of more than 10 robots every reader silently rejected the 11th
    robot's samples: robots 11 and 12 of a 12-robot session never got a command), the history's
    depth per instance, and max_samples = max_instances x that (Fast DDS refuses less). 128
    covers 32 robots with 4 processes each on wmr/health; a larger fleet raises it here.
  - data_sharing is OFF on every endpoint so that user data always takes the one transport of the
    participant (data sharing would otherwise be chosen automatically for our plain types).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wmr_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="wmr_participant" is_default_profile="true">
      <rtps>
        <name>wmr</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>wmr_udpv4_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- wmr/sensor and wmr/command, free-running (wall-clock pacing): newest sample only. -->
    <data_writer profile_name="wmr_sensor_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="wmr_sensor_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_writer profile_name="wmr_command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <!-- Depth 64, not 1: every writer of robot 1 writes the same instance, so with depth 1 a
         second writer (a misconfigured peer, an intruder) evicted the controller's command
         before the plant's once-a-cycle read; the command gate (services/gate) picks the
         controller's among what arrived. A writer sending more than 64 samples in one cycle
         can still evict it: only DDS Security keeps such a writer off the topic. -->
    <data_reader profile_name="wmr_command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos><resourceLimitsQos><max_samples>8192</max_samples><max_instances>128</max_instances><max_samples_per_instance>64</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- wmr/ground_truth and wmr/controller_state: recorded, so reliable with 1 s of slack. -->
    <data_writer profile_name="wmr_ground_truth_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos><resourceLimitsQos><max_samples>12800</max_samples><max_instances>128</max_instances><max_samples_per_instance>100</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_ground_truth_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos><resourceLimitsQos><max_samples>12800</max_samples><max_instances>128</max_instances><max_samples_per_instance>100</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_writer profile_name="wmr_controller_state_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos><resourceLimitsQos><max_samples>12800</max_samples><max_instances>128</max_instances><max_samples_per_instance>100</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_controller_state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos><resourceLimitsQos><max_samples>12800</max_samples><max_instances>128</max_instances><max_samples_per_instance>100</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- The four cyclic topics in lockstep (wmr/sensor, wmr/command, wmr/ground_truth,
         wmr/controller_state): every sample must reach every reader, the controller and the
         recorder alike, and nothing may wait on a wall-clock deadline. RELIABLE + KEEP_ALL with
         a window of 512 samples per robot: once 512 samples are unacknowledged by the slowest
         reader, the writer's write() blocks (at most max_blocking_time, 2 s, then it fails and
         the process reports which topic) until that reader catches up: the session runs at the
         pace of its slowest reader and loses nothing. Heartbeats every 20 ms, so a datagram lost
         under load is repaired within one period and acknowledgments keep the window open.
         This relies on two rules the processes keep (idl/README.md, "Lockstep"): no write to
         these topics from a Fast DDS listener thread (a blocked write there would hold the very
         thread that processes the ACKNACKs that unblock it), and writers quiesced (acknowledged,
         history cleared) before they are deleted. The small window also keeps each writer's
         history, which Fast DDS scans at every heartbeat and at deletion, short. sensor and
         command are TRANSIENT_LOCAL: a reader matched after the plant wrote sample 0 still gets
         it. No liveliness QoS (Fast DDS's default, AUTOMATIC with an infinite lease): in
         lockstep a dead peer is caught by the plant's reply timeout and by refused writes, and
         the 100 ms lease cost each reader a timer restart per sample (measured: about 20 % of
         the session's CPU time, idl/README.md). -->
    <data_writer profile_name="wmr_sensor_lockstep_writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_sensor_lockstep_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <data_writer profile_name="wmr_command_lockstep_writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_command_lockstep_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <data_writer profile_name="wmr_ground_truth_lockstep_writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_ground_truth_lockstep_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <data_writer profile_name="wmr_controller_state_lockstep_writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_controller_state_lockstep_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>65536</max_samples><max_instances>128</max_instances><max_samples_per_instance>512</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <!-- wmr/health: about 1 Hz and on change; late joiners get the last state of each process.
         Heartbeats every 50 ms (Fast DDS's default is 3 s): a reader acknowledges only on a
         heartbeat, so a process that waits for its last health sample to be acknowledged before
         it exits (every process does, within a bound) would otherwise wait up to 3 s. -->
    <data_writer profile_name="wmr_health_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>0</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_health_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- wmr-record's readers in real time (recorder/README.md, "Readers"): each is the topic's
         reader profile above with a deep history, nothing else changed. History depth and
         resource limits are the reader's own and take no part in matching, so these match the
         same writers with the same reliability, durability, deadline and liveliness. The
         shipped readers keep the newest sample only (KEEP_LAST 1 for wmr/sensor and
         wmr/health): right for a controller, but a recorder that takes its samples a moment
         late would lose every one overwritten meanwhile. KEEP_LAST 4096 per robot (64 for
         wmr/health) holds 0.2 s of a 20 000 msg/s flood; explicit resource limits, since Fast
         DDS's default max_samples_per_instance (400) would otherwise cap the depth. -->
    <data_reader profile_name="wmr_sensor_recorder_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>524288</max_samples><max_instances>128</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="wmr_command_recorder_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>524288</max_samples><max_instances>128</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="wmr_ground_truth_recorder_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>524288</max_samples><max_instances>128</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="wmr_controller_state_recorder_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos><resourceLimitsQos><max_samples>524288</max_samples><max_instances>128</max_instances><max_samples_per_instance>4096</max_samples_per_instance><allocated_samples>256</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="wmr_health_recorder_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos><resourceLimitsQos><max_samples>8192</max_samples><max_instances>128</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- wmr/recorder/request: what wmr-record is asked to do (pause, resume, split, snapshot).
         RELIABLE, VOLATILE: a request is for the recorders running when it is sent. KEEP_LAST 16
         per recorder name, so a burst of requests is served in order. -->
    <data_writer profile_name="wmr_recorder_request_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos><resourceLimitsQos><max_samples>2048</max_samples><max_instances>128</max_instances><max_samples_per_instance>16</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_recorder_request_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos><resourceLimitsQos><max_samples>2048</max_samples><max_instances>128</max_instances><max_samples_per_instance>16</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- wmr/recorder/status: the recorder's state, the answer to a request. TRANSIENT_LOCAL
         KEEP_LAST 1 per recorder: a tool that joins later sees the current state. -->
    <data_writer profile_name="wmr_recorder_status_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_recorder_status_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>128</max_samples><max_instances>128</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- wmr/parameter_request (issue 15): live parameter changes for a running process. RELIABLE,
         KEEP_LAST 32 per (robot, process), TRANSIENT_LOCAL: a request written before the
         controller's reader matched (discovery is per endpoint) still reaches it, and a controller
         restarted while its requester lives gets that requester's requests again. wmr-hil set
         exits after its answer, so nothing it sent outlives it (idl/README.md). -->
    <data_writer profile_name="wmr_parameter_request_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>128</max_instances><max_samples_per_instance>32</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_parameter_request_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>128</max_instances><max_samples_per_instance>32</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- wmr/parameter_answer: applied / scheduled / rejected, per request. RELIABLE, KEEP_LAST 32
         per (robot, process), TRANSIENT_LOCAL: a monitor or recorder that joins late still gets
         the last 32 answers, i.e. which changes are in force. -->
    <data_writer profile_name="wmr_parameter_answer_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>128</max_instances><max_samples_per_instance>32</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="wmr_parameter_answer_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos><resourceLimitsQos><max_samples>4096</max_samples><max_instances>128</max_instances><max_samples_per_instance>32</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

  </profiles>
</dds>
