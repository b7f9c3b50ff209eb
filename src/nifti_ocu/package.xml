<?xml version="1.0"?>
<package format="2">
  <name>nifti_ocu</name>
  <version>0.1.0</version>
  <description>Operator Control Unit of the NIFTi robot: a web page served by the robot's workspace (aiohttp,
    one websocket, no rosbridge) showing the map with its regions, graph, robot, path, frontiers and objects,
    the camera with its detections, the plans and the dialogue, and taking typed and spoken utterances, map
    clicks, object selections, buttons and direct control.</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>nifti_msgs</exec_depend>
  <exec_depend>nifti_toposeg</exec_depend>
  <exec_depend>python3-aiohttp</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rostest</test_depend>
</package>
