<!-- The default mission, headless: `bash catkin_ws_setup.sh demo` runs this file.
     The simulator (tunnel_accident), RBPF SLAM building /map, the topological graph of /map, navigation,
     vision (cars localized, approach nodes in /planner_graph) and the planner (RRN + RSN, idle until a task
     is posted on /planner/post_task), with a scripted waypoint tour of the tunnel that passes behind two
     crashed cars and enters the first side room, and the operator dialogue (type to the robot with
     `rosrun nifti_dialogue console`, or in the Operator Control Unit: open the URL the ocu node logs); it
     reports what it finds aloud and into ROS_HOME/nifti_voice.
     roslaunch launch/demo.launch rviz:=true   shows it in rviz/robot.rviz; tour:=false leaves the robot to the
     operator and the planner. -->
<launch>
  <arg name="world" default="tunnel_accident"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="tour" default="true"/>
  <arg name="ocu_host" default="127.0.0.1"/>
  <arg name="ocu_port" default="8080"/>
  <arg name="ocu_token" default=""/>

  <include file="$(dirname)/sim_slam.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="sync_expect" value="/nifti_slam /nav"/>
  </include>
  <include file="$(dirname)/toposeg.launch"/>
  <include file="$(dirname)/nav.launch"/>
  <include file="$(dirname)/vision.launch"/>
  <include file="$(dirname)/planner.launch"/>
  <include file="$(dirname)/dialogue.launch"/>
  <include file="$(dirname)/ocu.launch">
    <arg name="host" value="$(arg ocu_host)"/>
    <arg name="port" value="$(arg ocu_port)"/>
    <arg name="token" value="$(arg ocu_token)"/>
  </include>

  <!-- Waypoints in the odom frame (the robot's start pose); tuned for tunnel_accident. -->
  <node if="$(arg tour)" pkg="nifti_sim" type="teleop.py" name="waypoint_tour" output="screen">
    <rosparam param="waypoints">[[6.0, 0.0], [6.0, 3.5], [18.0, 3.5], [6.0, 3.5], [4.5, 6.0], [4.5, 12.0]]</rosparam>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/robot.rviz"/>
</launch>
