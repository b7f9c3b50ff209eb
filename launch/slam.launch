<!-- RBPF grid SLAM (nifti_slam): /scan + tf odom->base_link in, /map and tf map->odom out.
     roslaunch launch/slam.launch                                   (a real robot: defaults of config/slam.yaml)
     roslaunch launch/slam.launch overrides:=path/to/my_robot.yaml  (your own tuning on top of them)
     Parameters and their meaning: src/nifti_slam/README.md -->
<launch>
  <arg name="overrides" default="" doc="optional YAML of parameters loaded after config/slam.yaml"/>

  <node pkg="nifti_slam" type="slam_node" name="nifti_slam" output="screen">
    <rosparam file="$(dirname)/../src/nifti_slam/config/slam.yaml" command="load"/>
    <rosparam if="$(eval overrides != '')" file="$(arg overrides)" command="load"/>
  </node>
</launch>
