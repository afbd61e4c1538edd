<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS: no multicast leaves the machine. Every test and
     script sets CYCLONEDDS_URI to this file. On the robot, copy it and name the
     robot's network interface instead of lo. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <!-- Announce every QoS, defaults included: some ROS 2 stacks (@foxglove/ros2,
         which Foxglove's native ROS 2 connection uses) cannot parse a writer
         whose reliability is left at the RTPS default. -->
    <Compatibility>
      <ExplicitlyPublishQosSetToDefault>true</ExplicitlyPublishQosSetToDefault>
    </Compatibility>
  </Domain>
</CycloneDDS>
