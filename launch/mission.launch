<!-- The mission (paper: human-assisted exploration): the whole stack of demo.launch, an operator played from a
     script (nifti_dialogue operator_script_node: "explore the area and tell me what you find", "go behind the
     car" after the first car report, ...), the mission evaluator (under /evaluation: the only node that reads
     ground truth) and a rosbag of the mission. The evaluator writes report.json and report.html into `report`
     when the script is done and the robot idle, or when `duration` (simulated s) runs out, and the launch ends
     with it. `bash catkin_ws_setup.sh demo` runs this file headless.
     roslaunch launch/mission.launch report:=DIR [world:=NAME|PATH/world.yaml] [rate:=0] [operator:=FILE]
       [duration:=S] [bag:=false] [rviz:=true] -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0"/>
  <arg name="report"/>
  <arg name="operator" default="$(dirname)/operator/explore_and_report.yaml"/>
  <arg name="duration" default="0"/>
  <arg name="bag" default="true"/>
  <arg name="rviz" default="false"/>
  <!-- 2 Hz: the frames vision takes at most; each frame rendered costs the simulator, and at rate 0 every
       frame is waited for -->
  <arg name="camera_rate" default="2.0"/>
  <!-- true: the launch ends once the report is written (the evaluator is a required node) -->
  <arg name="end_with_report" default="true"/>
  <arg name="ocu_host" default="127.0.0.1"/>
  <arg name="ocu_port" default="8080"/>
  <arg name="ocu_token" default=""/>

  <include file="$(dirname)/demo.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="ocu_host" value="$(arg ocu_host)"/>
    <arg name="ocu_port" value="$(arg ocu_port)"/>
    <arg name="ocu_token" value="$(arg ocu_token)"/>
    <arg name="audio_dir" value="$(arg report)/audio"/>
  </include>

  <node pkg="nifti_dialogue" type="operator_script_node.py" name="operator_script" output="screen">
    <param name="script" value="$(arg operator)"/>
    <remap from="dialogue/operator" to="/dialogue/operator"/>
    <remap from="dialogue/history" to="/dialogue/history"/>
    <remap from="planner/status" to="/planner/status"/>
  </node>

  <group ns="evaluation">
    <node pkg="nifti_mission" type="mission_evaluator.py" name="mission_evaluator" output="screen"
          required="$(arg end_with_report)">
      <param name="world" value="$(arg world)"/>
      <param name="report_dir" value="$(arg report)"/>
      <param name="audio_dir" value="$(arg report)/audio"/>
      <param name="duration" value="$(arg duration)"/>
      <remap from="map" to="/map"/>
      <remap from="region_labels" to="/region_labels"/>
      <remap from="topological_graph" to="/topological_graph"/>
      <remap from="localized_objects" to="/localized_objects"/>
      <remap from="planner/plan" to="/planner/plan"/>
      <remap from="dialogue/history" to="/dialogue/history"/>
      <remap from="collision" to="/collision"/>
      <remap from="ground_truth/odom" to="/ground_truth/odom"/>
      <remap from="operator_done" to="/operator_script/done"/>
    </node>
  </group>

  <group if="$(arg bag)">
    <node pkg="topic_tools" type="throttle" name="camera_throttle"
          args="messages /omnicam/image_raw 1.0 /omnicam/image_raw_1hz"/>
    <node pkg="rosbag" type="record" name="mission_bag" output="log"
          args="-O $(arg report)/mission.bag /tf /tf_static /odom /scan /map /map_metadata /region_labels
                /topological_graph /planner_graph /bearing_detections /localized_objects /planner/plan
                /planner/history /planner/knowledge /dialogue/operator /dialogue/robot /dialogue/history
                /nav/path /collision /omnicam/image_raw_1hz /omnicam/camera_info"/>
  </group>
</launch>
