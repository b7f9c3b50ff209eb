<?xml version="1.0"?>
<package format="2">
  <name>nifti_nav</name>
  <version>0.1.0</version>
  <description>Navigation core of the NIFTi robot: costmap inflation, A* planning, frontier exploration,
    pure pursuit path following, laser collision checks and motion primitives (ROS-free Python), and the
    nav node with GotoPose, GotoNode, Move and Explore action servers.</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>nifti_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>nifti_sim</test_depend>
  <test_depend>nifti_slam</test_depend>
</package>
