<!-- The NIFTi simulator alone: world, robot, laser, omnicam, clock and ground truth.
     roslaunch launch/sim.launch world:=office_rescue rate:=2 rviz:=true
     world: a shipped world's name (tunnel_accident, office_rescue) or a path to any world.yaml -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0" doc="real-time factor; 0 = synchronous: as fast as the stack allows"/>
  <arg name="sync_expect" default="" doc="rate 0: participants the simulator waits for before its first step"/>
  <arg name="seed" default="0" doc="seed of odometry, laser and image noise"/>
  <arg name="camera_rate" default="5.0" doc="Hz of omnicam frames"/>
  <arg name="rviz" default="false"/>
  <arg name="standalone" default="true"
       doc="publish world->odom from ground truth for viewing; set false when SLAM provides map->odom"/>

  <param name="/use_sim_time" value="true"/>
  <!-- rate 0: nodes that take part in the synchronous stepping (SLAM, nav) read this (src/nifti_sim/README.md) -->
  <param name="/sim_sync/enabled" value="$(eval float(rate) == 0)"/>

  <node pkg="nifti_sim" type="sim_node.py" name="nifti_sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
    <param name="publish_world_tf" value="$(arg standalone)"/>
    <param name="sync_expect" value="$(arg sync_expect)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/sim.rviz"/>
</launch>
