<!-- Simulator + SLAM tuned for the simulated laser: roslaunch launch/sim_slam.launch world:=office_rescue -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="sync_expect" default="/nifti_slam"/>
  <arg name="camera_rate" default="5.0" doc="Hz of omnicam frames"/>
  <include file="$(dirname)/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="sync_expect" value="$(arg sync_expect)"/>
    <arg name="standalone" value="false"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
  </include>
  <include file="$(dirname)/slam.launch">
    <arg name="overrides" value="$(dirname)/../src/nifti_slam/config/sim.yaml"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/slam.rviz"/>
</launch>
