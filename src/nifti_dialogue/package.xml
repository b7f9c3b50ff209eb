<?xml version="1.0"?>
<package format="2">
  <name>nifti_dialogue</name>
  <version>0.1.0</version>
  <description>Operator dialogue of the NIFTi robot: typed and spoken commands, questions and clarifications
    understood against the planner's knowledge and turned into planner tasks (ROS-free core), speech
    recognition with a grammar built from that knowledge (pocketsphinx), and loud spoken reports of what the
    robot finds and how its plans go (espeak-ng).</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>nifti_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>espeak-ng</exec_depend>
  <exec_depend>sox</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rostest</test_depend>
</package>
