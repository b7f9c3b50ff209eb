<?xml version="1.0"?>
<package format="2">
  <name>nifti_mission</name>
  <version>0.1.0</version>
  <description>The mission as a whole: the launch file that runs the human-assisted exploration mission, and
    its evaluation against ground truth (a listening node under /evaluation) with the mission report
    (report.json, a self-contained report.html) and the mission benchmark.</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosnode</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>topic_tools</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>nifti_msgs</exec_depend>
  <exec_depend>nifti_sim</exec_depend>
  <exec_depend>nifti_dialogue</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rostest</test_depend>
</package>
