<?xml version="1.0" encoding="UTF-8"?>
<!--
  gwnav QoS profiles for Fast DDS 2.9 (the only place QoS is set; code never builds QoS by hand,
  because XML applies only through create_*_with_profile and the *_QOS_DEFAULT constants).

  Participant (transport) profiles
    loopback   the default. UDPv4 on 127.0.0.1 only: built-in transports off (no shared memory,
               no UDP on other interfaces), discovery by unicast initial peer 127.0.0.1, and an
               explicit metatraffic unicast locator so no multicast locator is ever created or
               announced. Restartable: kill -9 leaves nothing behind and peers reconnect.
    local      shared memory (32 MiB segment: a 1.2 MB PolicyWeights fits without fragmenting the
               segment) plus the same UDPv4 loopback transport for discovery and as fallback.
               Faster for big samples, but 2.9.1 shared memory does not reconnect to a peer that
               crashed and restarted: use it for processes that stop cleanly.
    secure     the loopback transport with DDS Security's built-in plugins: PKI-DH authentication,
               Access-Permissions (signed governance and permissions) and AES-GCM-GMAC
               cryptography. The plugins are named here; the files (which CA, which role's
               certificate, key and permissions) are added by the code from the PKI folder that
               deploy/pki.sh makes (idl/dds/participant_security.h). Discovery is the same
               simple discovery with unicast initial peers as loopback: Fast DDS 2.9.1 does not
               combine Security with the Discovery Server (2.10 does).
    multihost  a cluster over several machines (deploy/cluster.sh up --hosts FILE): UDPv4 only,
               bound to this host's address, discovery by unicast announcements to every host of
               the cluster (no multicast, no Discovery Server: README, "Many machines", says why).
               The addresses are not in this file, because they differ per host: the process
               adds them from dds.peer_addresses / --dds-peers (idl/dds/participant_addresses.h),
               as the property gwnav.multihost asks. A larger lease (20 s) rides out a short
               network outage without dropping the peer; a longer outage ends in rediscovery.
  All raise maxInitialPeersRange to 64 so up to 64 participants on one host find each other
  (the default 4 only reaches participant ids 0-3), and use 4 MiB socket buffers (7 k against
  27-35 k msg/s for 1 KB reliable samples between two processes on a 2-core machine).

  Endpoint profiles are named <topic>_writer / <topic>_reader after the topic table of
  docs/architecture.md, section 5; the table in idl/dds/topics.cc maps each type to them.
  data_sharing is OFF everywhere: our types are unbounded, so Fast DDS could not use it anyway,
  and saying so keeps behaviour explicit.

  Intra-process delivery is off: a writer and a reader in one process talk over the same
  transport as two processes do. Fast DDS 2.9.1 delivers in-process samples by calling the
  reader directly, and when that reader's KEEP_ALL history is full (EpisodeChunk's 64 untaken
  chunks) the writer's sample is neither stored nor acknowledged: the writer then blocks for
  its whole max_blocking_time (1 s). Measured with the old ingest_bench (writer and reader in
  one process, 300-step chunks): 15-37 chunks/s, write() timing out about once a second, against
  1,070-1,145 chunks/s with intra-process delivery off. No gwnav process needs the in-process
  path (actors, learner, tracker, manipulator and testbench each write topics they do not read),
  and tests that put both ends in one process now see what deployed processes see.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>gw_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <!-- Its interface whitelist is added by the process: this host's address only. -->
        <transport_id>gw_udp_host</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>gw_shm_32mib</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="loopback" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- 20 s by default: a crashed peer would linger that long. -->
            <leaseDuration><sec>10</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>gw_udp_loopback</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <participant profile_name="secure">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>gw_udp_loopback</transport_id>
        </userTransports>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <participant profile_name="local">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>gw_shm_32mib</transport_id>
          <transport_id>gw_udp_loopback</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <participant profile_name="multihost">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- Every announcement goes to maxInitialPeersRange (64) ports on every host: 24
                 participants on 3 hosts put 1.95 MB/s on the links (tests/bench/
                 discovery_bench.sh). 5 s would cut that by 2.5 (measured 0.78 MB/s), but the
                 running participants answer a newcomer only at their next announcement, so it
                 took up to 5 s to be seen, longer than a monitor's discovery window: 2 s. -->
            <leaseDuration><sec>20</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>gw_udp_host</transport_id>
        </userTransports>
        <propertiesPolicy>
          <properties>
            <property><name>gwnav.multihost</name><value>true</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- ===== EpisodeChunk: actor -> learner. Reliable, volatile, and flow-controlled by the
         writer's history: KEEP_ALL with at most 8 unacknowledged chunks, so write() blocks
         (up to max_blocking_time, then returns false and the actor keeps the chunk) instead of
         overwriting. The first design had writer keep-last 64; measured with wire_bench
         (15 writers, 49 KB chunks, loopback): keep-last 64 collapsed to ~180 chunks/s with
         1.2 M UDP receive-buffer drops (64 chunks x 15 writers overflow the 4 MiB socket
         buffer and every drop costs a repair), KEEP_ALL/8 gave ~12,000 chunks/s and no drop,
         16 gave drops again. A short heartbeat repairs a loss in ~50 ms, not 3 s. ===== -->
    <data_writer profile_name="episode_chunk_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>8</max_samples>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- The reader holds at most 64 chunks the learner has not taken. The learner takes every
         chunk and holds the actors back with gw/rl/IngestGate instead (learner_node.h): a full
         KEEP_ALL reader here refuses each new sample, and Fast DDS 2.9.1 then repairs and refuses
         it again at once, without end (measured on a 15-actor cluster that the learner held back
         this way: each chunk sent about 100 times a second, 575 MB/s on loopback). The limit is
         what holds back writers that do not heed the gate. With 4096 here a 15-actor cluster on
         2 cores queued thousands of episodes (minutes of stale data) before any actor felt the
         limit, and the learner got 1/16 of the CPU (measured: 14 updates/s, 470 env steps/s). -->
    <data_reader profile_name="episode_chunk_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <!-- Acknowledge at once. The default 5 ms wait before answering a heartbeat paced each
           writer: 8 unacknowledged chunks per acknowledgement round trip, 1,269-1,307 chunks/s
           from one writer process (ingest_bench, 3 runs) while the learner idled. Answering at
           once: 9,456-11,159. With 15 writers on 2 cores, where the CPU is the limit, it costs
           about a fifth (ingest_bench median 1.75 M against 2.18 M transitions/s; README,
           Benchmarks), still far above what training takes. -->
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- ===== PolicyWeights: learner -> actors, testbench. The newest one only, and a reader
         that joins late still gets it (transient-local on both ends). ===== -->
    <data_writer profile_name="policy_weights_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind>
          <max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="policy_weights_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- ===== ActorStatus: keyed by actor id; the newest heartbeat per actor for late joiners.
         Manual liveliness: an actor asserts it with every heartbeat (>= 1 Hz), so a killed
         actor is seen as gone 3 s later. max_instances is 10 by default: raised. ===== -->
    <data_writer profile_name="actor_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>1</sec><nanosec>0</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="actor_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>3</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== ActorControl: operator / learner -> actors, keyed by actor id. Volatile on
         purpose: a restarted actor must not obey a stale STOP. ===== -->
    <data_writer profile_name="actor_control_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="actor_control_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== EvalResult: actor -> learner, monitors; the last 100 for late joiners. ===== -->
    <data_writer profile_name="eval_result_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="eval_result_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== IngestGate: learner -> actors, on every change. The newest one only, and an actor
         that joins late still gets it (transient-local on both ends). ===== -->
    <data_writer profile_name="ingest_gate_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="ingest_gate_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== TrainingStats: learner -> monitors at 1 Hz; the last 10 for late joiners. ===== -->
    <data_writer profile_name="training_stats_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="training_stats_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== FluoroFrame: imaging -> tracker. Best effort: a late frame is worthless. ===== -->
    <data_writer profile_name="fluoro_frame_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fluoro_frame_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- ===== TrackingPoints: tracker -> testbench actor at 7.5 Hz. Deadline = 2 frame
         periods (266.7 ms): a missed deadline means tracking is lost. Lifespan 100 ms: a
         stale tip position must never drive the wire. ===== -->
    <data_writer profile_name="tracking_points_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>266666667</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="tracking_points_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>266666667</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== ManipulatorCommand: testbench actor -> manipulator. Reliable, newest only,
         deadline 2 control periods, lifespan 100 ms. Exclusive ownership: the manipulator
         obeys the strongest live writer, so a safety or teleop writer (strength 100) outranks
         the policy (strength 10) the moment it writes; the manipulator's safety layer then
         takes the policy's commands again only after the operator's COMMAND_RELEASE. ===== -->
    <data_writer profile_name="manipulator_command_policy_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>266666667</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>10</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_writer profile_name="manipulator_command_safety_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>266666667</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>100</value></ownershipStrength>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="manipulator_command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>266666667</nanosec></period></deadline>
        <lifespan><duration><sec>0</sec><nanosec>100000000</nanosec></duration></lifespan>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== ManipulatorState: manipulator -> any, best effort, newest only. ===== -->
    <data_writer profile_name="manipulator_state_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="manipulator_state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- ===== Monitors: best effort and volatile, so they are compatible with every writer
         above and never hold a reliable writer back. Room for 1024 instances, as the
         ActorStatus reader (the default 10 would refuse the eleventh actor's heartbeats). ===== -->
    <data_reader profile_name="monitor_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- The same for ManipulatorCommand, whose writers have EXCLUSIVE ownership: a SHARED
         reader does not match them. It sees what the manipulator obeys, the strongest writer's
         commands (an operator's over the policy's). -->
    <data_reader profile_name="monitor_exclusive_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
