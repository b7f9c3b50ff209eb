<!-- The whole stack in the simulator, headless, with the operator at the Operator Control Unit (open the URL the
     ocu node logs) or the text console (`rosrun nifti_dialogue console`): the simulator, RBPF SLAM building
     /map, the topological graph of /map, navigation, vision (objects localized, approach nodes in
     /planner_graph), the planner (RRN + RSN, idle until a task is posted on /planner/post_task), the dialogue
     and the voice (reports aloud, kept as WAVs in audio_dir). Nothing moves the robot but the planner's plans.
     launch/mission.launch runs this with a scripted operator, scores it and writes the mission report.
     roslaunch launch/demo.launch [world:=NAME|PATH/world.yaml] [rate:=R (0: synchronous)] [rviz:=true] -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="camera_rate" default="5.0" doc="Hz of omnicam frames (vision takes at most 2 Hz of them)"/>
  <arg name="ocu_host" default="127.0.0.1"/>
  <arg name="ocu_port" default="8080"/>
  <arg name="ocu_token" default=""/>
  <!-- where the robot's utterances are kept as WAV files; "" = $ROS_HOME/nifti_voice -->
  <arg name="audio_dir" default=""/>

  <include file="$(dirname)/sim_slam.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="sync_expect" value="/nifti_slam /nav"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
  </include>
  <include file="$(dirname)/toposeg.launch"/>
  <include file="$(dirname)/nav.launch"/>
  <include file="$(dirname)/vision.launch"/>
  <include file="$(dirname)/planner.launch"/>
  <include file="$(dirname)/dialogue.launch">
    <arg name="audio_dir" value="$(arg audio_dir)"/>
  </include>
  <include file="$(dirname)/ocu.launch">
    <arg name="host" value="$(arg ocu_host)"/>
    <arg name="port" value="$(arg ocu_port)"/>
    <arg name="token" value="$(arg ocu_token)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/robot.rviz"/>
</launch>
