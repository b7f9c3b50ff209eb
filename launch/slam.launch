<!-- RBPF grid SLAM (nifti_slam): /scan + tf odom->base_link in, /map and tf map->odom out.
     roslaunch launch/slam.launch              (with a running simulator or robot drivers)
     Parameters and their meaning: src/nifti_slam/README.md -->
<launch>
  <arg name="particles" default="15"/>

  <node pkg="nifti_slam" type="slam_node" name="nifti_slam" output="screen">
    <param name="particles" value="$(arg particles)"/>
    <rosparam file="$(dirname)/../src/nifti_slam/config/slam.yaml" command="load"/>
  </node>
</launch>
