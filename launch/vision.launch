<!-- Vision (nifti_vision): car detector + online fern detectors on /omnicam -> /bearing_detections (rays in
     map); greedy RANSAC localizer nodelet -> /localized_objects (+ /localized_objects/markers); approach nodes
     added to the graph -> /planner_graph (+ /planner_graph/markers). Needs tf map -> omnicam (SLAM running),
     /map, /topological_graph and /region_labels (toposeg). roslaunch launch/vision.launch
     Teach an instance: rosservice call /vision/learn_instance "{label: container, box: {x_offset: 500,
     y_offset: 100, width: 40, height: 40}}". Parameters: the nodes' docstrings and bearing_localizer.h. -->
<launch>
  <arg name="d_min" default="20"/>
  <!-- where learnt instances are kept across runs (relative: in ROS_HOME); "" keeps none -->
  <arg name="instances_file" default="nifti_vision_instances.npz"/>
  <node pkg="nifti_vision" type="detector_node.py" name="vision" output="screen">
    <param name="instances_file" value="$(arg instances_file)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="vision_manager" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="localizer" args="load nifti_vision/LocalizerNodelet vision_manager"
        output="screen">
    <param name="d_min" value="$(arg d_min)"/>
  </node>
  <node pkg="nifti_vision" type="object_graph_node.py" name="object_graph" output="screen"/>
</launch>
