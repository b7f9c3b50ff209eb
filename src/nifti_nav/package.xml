<?xml version="1.0"?>
<package format="2">
  <name>nifti_nav</name>
  <version>0.1.0</version>
  <description>Navigation core of the NIFTi robot: costmap inflation, A* planning, frontier exploration,
    pure pursuit path following, laser collision checks and simple motion primitives (ROS-free Python).</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
