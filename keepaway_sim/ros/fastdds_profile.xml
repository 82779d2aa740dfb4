<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS defaults for keepaway's nodes: a reliable sample lost on the way (e.g. a full
     shared-memory queue under load) is repaired within ~20 ms instead of the default 3 s
     heartbeat period, so lockstep never waits seconds for a decision that was already sent. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <data_writer profile_name="keepaway_default_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
    </times>
  </data_writer>
  <data_reader profile_name="keepaway_default_reader" is_default_profile="true">
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
  </data_reader>
</profiles>
