<!-- Operator dialogue (nifti_dialogue): /dialogue/operator (nifti_msgs/OperatorTurn, typed or from speech) ->
     dialogue node -> tasks on /planner/post_task, stop on /planner/interrupt; answers, questions back and reports
     on /dialogue/robot (nifti_msgs/RobotTurn), the history on /dialogue/history. Speech in: speech node
     (~recognize service: WAV bytes -> text; push-to-talk with ~device). Speech out: voice node speaks every
     RobotTurn loudly (espeak-ng) and keeps each as a WAV in audio_dir.
     roslaunch launch/dialogue.launch (with the planner running); then rosrun nifti_dialogue console.
     Parameters: the nodes' docstrings (src/nifti_dialogue/scripts). -->
<launch>
  <!-- where the robot's utterances are kept as WAV files; "" = $ROS_HOME/nifti_voice -->
  <arg name="audio_dir" default=""/>
  <!-- ALSA capture device for push-to-talk (e.g. default, hw:1); "" = the ~recognize service only -->
  <arg name="capture_device" default=""/>

  <node pkg="nifti_dialogue" type="dialogue_node.py" name="dialogue" output="screen">
    <remap from="dialogue/operator" to="/dialogue/operator"/>
    <remap from="dialogue/robot" to="/dialogue/robot"/>
    <remap from="dialogue/history" to="/dialogue/history"/>
    <remap from="planner/knowledge" to="/planner/knowledge"/>
    <remap from="planner/plan" to="/planner/plan"/>
    <remap from="localized_objects" to="/localized_objects"/>
  </node>
  <node pkg="nifti_dialogue" type="speech_node.py" name="speech" output="screen">
    <param name="device" value="$(arg capture_device)"/>
    <remap from="dialogue/operator" to="/dialogue/operator"/>
    <remap from="dialogue/robot" to="/dialogue/robot"/>
    <remap from="planner/knowledge" to="/planner/knowledge"/>
  </node>
  <node pkg="nifti_dialogue" type="voice_node.py" name="voice" output="screen">
    <param if="$(eval audio_dir != '')" name="audio_dir" value="$(arg audio_dir)"/>
    <remap from="dialogue/robot" to="/dialogue/robot"/>
  </node>
</launch>
