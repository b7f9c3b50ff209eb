<!-- Topological segmentation (nifti_toposeg): /map in; map_nodes, topological_graph, region_labels and
     /toposeg/markers out. roslaunch launch/toposeg.launch (with SLAM or any /map publisher running)
     Parameters: src/nifti_toposeg/README.md -->
<launch>
  <arg name="config" default="$(dirname)/../src/nifti_toposeg/config/toposeg.yaml"/>

  <node pkg="nodelet" type="nodelet" name="toposeg_manager" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="map_nodes" args="load nifti_toposeg/MapNodesNodelet toposeg_manager"
        output="screen">
    <rosparam file="$(arg config)" command="load"/>
  </node>
  <node pkg="nifti_toposeg" type="toposeg_node.py" name="toposeg" output="screen">
    <rosparam file="$(arg config)" command="load"/>
  </node>
</launch>
