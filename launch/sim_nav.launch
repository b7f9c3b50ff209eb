<!-- Simulator + SLAM + topological graph + navigation, no scripted drive: send goals to /nav/goto_pose,
     /nav/goto_node, /nav/move or /nav/explore, or use rviz's 2D Nav Goal (published on /nav/goal).
     roslaunch launch/sim_nav.launch world:=office_rescue rate:=2 -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="sync_expect_more" default="" doc="rate 0: more participants the simulator waits for (a bench that holds the clock)"/>
  <include file="$(dirname)/sim_slam.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="sync_expect" value="/nifti_slam /nav $(arg sync_expect_more)"/>
  </include>
  <include file="$(dirname)/toposeg.launch"/>
  <include file="$(dirname)/nav.launch"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/robot.rviz"/>
</launch>
