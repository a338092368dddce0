<?xml version="1.0" encoding="UTF-8"?>
<!--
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
    domain on this host) and metatrafficUnicastLocatorList pins the participant's own discovery
    locator. metatrafficMulticastLocatorList is left EMPTY on purpose: when a unicast metatraffic
    locator is given, 2.9.1 adds no multicast locator (verified by
    LoopbackTest.ParticipantQosIsLoopbackOnly and .UdpSocketsAreBoundToLoopbackOnly in
    services/dds/test/loopback_test.cpp; with the multicast list left to Fast DDS's default
    the process holds a socket bound to 239.255.0.1), so no 239.255.0.1 traffic exists.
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
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="wmr_sensor_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_writer profile_name="wmr_command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="wmr_command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- wmr/sensor and wmr/command in lockstep: every sample must arrive, no deadline.
         TRANSIENT_LOCAL: a reader that matches after the plant wrote sample 0 (the plant cannot
         tell the controller's sensor reader from a recorder's) still gets it, so there is no
         start-up race. KEEP_LAST 5000 with max_samples_per_instance 5000 set explicitly: the
         earlier "depth 1000" left Fast DDS's default of 400 samples per instance in force, and
         a recorder acknowledging only at 50 ms heartbeats, on a busy host, fell more than 400
         samples behind: 2 of 5 main-job sessions lost short runs of samples (2-15 seqs, 36-85
         per 140 s session; inferred: a datagram lost at the busy reader could no longer be
         repaired). KEEP_ALL with flow control fixed that but stalled one lockstep session in
         about 20 for the 5 s max_blocking_time (not understood), so the history stays KEEP_LAST
         and never blocks the loop; the plant also waits for every wmr/sensor reader. -->
    <data_writer profile_name="wmr_sensor_lockstep_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos><resourceLimitsQos><max_samples>80000</max_samples><max_instances>16</max_instances><max_samples_per_instance>5000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_sensor_lockstep_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos><resourceLimitsQos><max_samples>80000</max_samples><max_instances>16</max_instances><max_samples_per_instance>5000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <data_writer profile_name="wmr_command_lockstep_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos><resourceLimitsQos><max_samples>80000</max_samples><max_instances>16</max_instances><max_samples_per_instance>5000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_command_lockstep_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos><resourceLimitsQos><max_samples>80000</max_samples><max_instances>16</max_instances><max_samples_per_instance>5000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <!-- wmr/ground_truth and wmr/controller_state: recorded, so reliable with 1 s of slack. -->
    <data_writer profile_name="wmr_ground_truth_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="wmr_ground_truth_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_writer profile_name="wmr_controller_state_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="wmr_controller_state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>15000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- wmr/ground_truth and wmr/controller_state in lockstep (no wall-clock deadline): every
         sample must reach the session launcher and the recorder, so KEEP_ALL with flow control:
         once 2000 samples of one robot are unacknowledged the plant's write blocks (up to 5 s) until the
         slowest reader catches up, instead of overwriting what it has not read yet.
         Lockstep writers send heartbeats every 50 ms (Fast DDS's default is 3 s), so a datagram
         lost under load is repaired at once instead of stalling the loop or losing the tail. -->
    <data_writer profile_name="wmr_ground_truth_lockstep_writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>32000</max_samples><max_instances>16</max_instances><max_samples_per_instance>2000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_ground_truth_lockstep_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>32000</max_samples><max_instances>16</max_instances><max_samples_per_instance>2000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <data_writer profile_name="wmr_controller_state_lockstep_writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>32000</max_samples><max_instances>16</max_instances><max_samples_per_instance>2000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>40000000</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
    </data_writer>
    <data_reader profile_name="wmr_controller_state_lockstep_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>32000</max_samples><max_instances>16</max_instances><max_samples_per_instance>2000</max_samples_per_instance><allocated_samples>200</allocated_samples></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
    </data_reader>
    <!-- wmr/health: about 1 Hz and on change; late joiners get the last state of each process. -->
    <data_writer profile_name="wmr_health_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration><announcement_period><sec>1</sec><nanosec>0</nanosec></announcement_period></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="wmr_health_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration></liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

  </profiles>
</dds>
