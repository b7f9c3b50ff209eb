<!-- Operator Control Unit (nifti_ocu): a web page served by the ocu node; open the URL it logs
     ("OCU: open http://127.0.0.1:8080/?token=..."). The page shows /map with the regions (/region_labels), the
     graph (/planner_graph, or /topological_graph before vision adds approach nodes), the robot (tf map ->
     base_link, /odom), /nav/path, /nav/frontiers, /localized_objects, the camera (/omnicam/image_raw with
     /bearing_detections), the plans (/planner/plan, /planner/history, /planner/status) and the dialogue
     (/dialogue/history). What the operator types, says (/speech/recognize), clicks and presses goes to
     /dialogue/operator; direct control to /planner/direct; Stop also halts nav at once on /nav/halt. roslaunch launch/ocu.launch (with the rest running).
     Parameters: nifti_ocu.OcuParams (src/nifti_ocu/src/nifti_ocu/params.py, README). -->
<launch>
  <!-- 127.0.0.1 serves this machine only; 0.0.0.0 every interface (the token still guards every request) -->
  <arg name="host" default="127.0.0.1"/>
  <arg name="port" default="8080"/>
  <!-- "" = a new random token at every start -->
  <arg name="token" default=""/>
  <node pkg="nifti_ocu" type="ocu_node.py" name="ocu" output="screen">
    <param name="host" value="$(arg host)"/>
    <param name="port" value="$(arg port)"/>
    <param name="token" value="$(arg token)"/>
    <remap from="map" to="/map"/>
    <remap from="region_labels" to="/region_labels"/>
    <remap from="planner_graph" to="/planner_graph"/>
    <remap from="topological_graph" to="/topological_graph"/>
    <remap from="localized_objects" to="/localized_objects"/>
    <remap from="nav/path" to="/nav/path"/>
    <remap from="nav/frontiers" to="/nav/frontiers"/>
    <remap from="omnicam/image_raw" to="/omnicam/image_raw"/>
    <remap from="bearing_detections" to="/bearing_detections"/>
    <remap from="odom" to="/odom"/>
    <remap from="planner/plan" to="/planner/plan"/>
    <remap from="planner/history" to="/planner/history"/>
    <remap from="planner/status" to="/planner/status"/>
    <remap from="planner/direct" to="/planner/direct"/>
    <remap from="dialogue/history" to="/dialogue/history"/>
    <remap from="dialogue/operator" to="/dialogue/operator"/>
    <remap from="halt" to="/nav/halt"/>
    <remap from="speech/recognize" to="/speech/recognize"/>
  </node>
</launch>
