<?xml version="1.0" encoding="UTF-8"?>
<!-- Several hosts: UDPv4 on every interface with multicast discovery; for routed networks
     without multicast, add initial peers or use a Fast DDS Discovery Server.
     The per-topic QoS are the same as in the sibling profile (loopback.xml) but for the three
     topics of the lockstep tick, RELIABLE here: over a real network datagrams do get lost, and
     a reliable writer resends one once the reader reports the gap, where a best-effort one
     leaves it to the simulator's resend_ms. Transports and discovery differ too. Keep them in
     step when a topic is added. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="eco_participant">
      <rtps>
        <userTransports>
          <transport_id>udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <!-- A participant that stops announcing itself (killed, hung, cut off) is dropped, and
               its endpoints unmatched, after 5 s instead of Fast DDS's 20 s: the bound within
               which a service notices a lost peer. -->
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- eco/v2x/spat: keep-last like a broadcast (newest wins), but reliable: a lost SPaT makes
         a policy act on stale timing, and evaluations through the deployment must be exact.
         Over a lossy radio link this would be BEST_EFFORT. Transient-local: a policy matched
         with the SPaT service only after the first tick's frame went out (discovery racing the
         simulator's start; a DDS Security handshake on a loaded host takes long enough) still
         gets the frames it waits for. -->
    <data_writer profile_name="eco/v2x/spat">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/v2x/spat: keep-last like a broadcast (newest wins), but reliable: a lost SPaT makes
         a policy act on stale timing, and evaluations through the deployment must be exact.
         Over a lossy radio link this would be BEST_EFFORT. Transient-local: a policy matched
         with the SPaT service only after the first tick's frame went out (discovery racing the
         simulator's start; a DDS Security handshake on a loaded host takes long enough) still
         gets the frames it waits for. -->
    <data_reader profile_name="eco/v2x/spat">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/v2x/map: late joiners get the map -->
    <data_writer profile_name="eco/v2x/map">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>5000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/v2x/map: late joiners get the map -->
    <data_reader profile_name="eco/v2x/map">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>5000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/v2x/vehicle_state: the emission monitor integrates every tick; a deep history lets it
         catch up when the simulator runs flat out -->
    <data_writer profile_name="eco/v2x/vehicle_state">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles). A vehicle's
             unread ticks must fit the simulator's lead over its monitors (monitor_window_ticks,
             200; 64 did not). max_samples must cover max_instances x max_samples_per_instance;
             memory is taken as samples come. -->
        <resourceLimitsQos>
          <max_samples>5120000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms (Fast DDS's default: 3 s): a reader acknowledges within it,
           so the simulator's wait for its monitors at an episode's end is short. -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- eco/v2x/vehicle_state: the emission monitor integrates every tick; a deep history lets it
         catch up when the simulator runs flat out -->
    <data_reader profile_name="eco/v2x/vehicle_state">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles). A vehicle's
             unread ticks must fit the simulator's lead over its monitors (monitor_window_ticks,
             200; 64 did not). max_samples must cover max_instances x max_samples_per_instance;
             memory is taken as samples come. -->
        <resourceLimitsQos>
          <max_samples>5120000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/v2x/perception: one frame per tick with every AV's perception, one instance per simulator -->
    <data_writer profile_name="eco/v2x/perception">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <!-- max_samples must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>128</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/v2x/perception: one frame per tick with every AV's perception, one instance per simulator -->
    <data_reader profile_name="eco/v2x/perception">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <!-- max_samples must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>128</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/control/command: one batch per policy process and tick, one instance per policy process
         (an on-board unit is one: thousands of them) -->
    <data_writer profile_name="eco/control/command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/control/command: one batch per policy process and tick, one instance per policy process
         (an on-board unit is one: thousands of them) -->
    <data_reader profile_name="eco/control/command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/sim/clock: closes each tick; as deep as the vehicle states' ticks -->
    <data_writer profile_name="eco/sim/clock">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
        <!-- One instance per simulator. A simulator flat out runs up to monitor_window_ticks
             (200, configs/services/simulator.yaml) ahead of its monitors, so their unread ticks
             must fit (64 did not: a monitor in a container lost clocks). max_samples must cover
             max_instances x max_samples_per_instance; memory is taken as samples come. -->
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms (Fast DDS's default: 3 s): a reader acknowledges within it,
           so the simulator's wait for its monitors at an episode's end is short. -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- eco/sim/clock: closes each tick; as deep as the vehicle states' ticks -->
    <data_reader profile_name="eco/sim/clock">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
        <!-- One instance per simulator. A simulator flat out runs up to monitor_window_ticks
             (200, configs/services/simulator.yaml) ahead of its monitors, so their unread ticks
             must fit (64 did not: a monitor in a container lost clocks). max_samples must cover
             max_instances x max_samples_per_instance; memory is taken as samples come. -->
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/sim/signal_controller: raw controller state for the SPaT service -->
    <data_writer profile_name="eco/sim/signal_controller">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/sim/signal_controller: raw controller state for the SPaT service -->
    <data_reader profile_name="eco/sim/signal_controller">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/sim/episode: a restarted service learns the running episode -->
    <data_writer profile_name="eco/sim/episode">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>40000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- A heartbeat every 100 ms (Fast DDS's default: 3 s): a reader acknowledges within it,
           so the simulator's wait for its monitors at an episode's end is short. -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- eco/sim/episode: a restarted service learns the running episode -->
    <data_reader profile_name="eco/sim/episode">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>40000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/fleet/emission_report: 1 Hz reports -->
    <data_writer profile_name="eco/fleet/emission_report">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>80000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/fleet/emission_report: 1 Hz reports -->
    <data_reader profile_name="eco/fleet/emission_report">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>80000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/fleet/trip: finished trips -->
    <data_writer profile_name="eco/fleet/trip">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>320000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/fleet/trip: finished trips -->
    <data_reader profile_name="eco/fleet/trip">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <!-- One instance per vehicle (Fast DDS's default of 10 would drop vehicles); max_samples
             must cover max_instances x max_samples_per_instance. -->
        <resourceLimitsQos>
          <max_samples>320000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/train/weights: the newest policy per run, to late joiners too (workers, a deployed eco-policy); policies exceed a datagram, so the writer publishes asynchronously and fragments -->
    <data_writer profile_name="eco/train/weights">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <!-- eco/train/weights: the newest policy per run, to late joiners too (workers, a deployed eco-policy); policies exceed a datagram, so the writer publishes asynchronously and fragments -->
    <data_reader profile_name="eco/train/weights">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/train/task: each worker's current assignment (one instance per worker), kept for a worker that (re)joins -->
    <data_writer profile_name="eco/train/task">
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
      </qos>
    </data_writer>
    <!-- eco/train/task: each worker's current assignment (one instance per worker), kept for a worker that (re)joins -->
    <data_reader profile_name="eco/train/task">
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
      </qos>
    </data_reader>
    <!-- eco/train/rollout: transitions to the trainer: nothing may be lost or dropped, a batch is large (asynchronous, fragmented) -->
    <data_writer profile_name="eco/train/rollout">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <!-- eco/train/rollout: transitions to the trainer: nothing may be lost or dropped, a batch is large (asynchronous, fragmented) -->
    <data_reader profile_name="eco/train/rollout">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4096</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- eco/train/worker_status: workers' heartbeats, newest per worker -->
    <data_writer profile_name="eco/train/worker_status">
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
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!-- eco/train/worker_status: workers' heartbeats, newest per worker -->
    <data_reader profile_name="eco/train/worker_status">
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
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
