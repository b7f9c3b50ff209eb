<!-- The NIFTi simulator alone: world, robot, laser, omnicam, clock and ground truth.
     roslaunch launch/sim.launch world:=office_rescue rate:=2 rviz:=true
     world: a shipped world's name (tunnel_accident, office_rescue) or a path to any world.yaml -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0" doc="real-time factor; 0 = as fast as possible"/>
  <arg name="seed" default="0" doc="seed of odometry, laser and image noise"/>
  <arg name="rviz" default="false"/>
  <arg name="standalone" default="true"
       doc="publish world->odom from ground truth for viewing; set false when SLAM provides map->odom"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="nifti_sim" type="sim_node.py" name="nifti_sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_world_tf" value="$(arg standalone)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/sim.rviz"/>
</launch>
