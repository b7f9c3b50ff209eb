<!-- Simulator + SLAM: roslaunch launch/sim_slam.launch world:=office_rescue -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0"/>
  <include file="$(dirname)/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="standalone" value="false"/>
  </include>
  <include file="$(dirname)/slam.launch"/>
</launch>
