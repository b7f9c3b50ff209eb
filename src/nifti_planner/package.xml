<?xml version="1.0"?>
<package format="2">
  <name>nifti_planner</name>
  <version>0.1.0</version>
  <description>Logic-based robot control of the NIFTi robot: the Temporal Flexible Situation Calculus model
    and task library (eclipse/, SWI-Prolog) driven through the machine query interface, the execution
    monitor, the robot node (RRN) and the service node (RSN).</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>nifti_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>swi-prolog-nox</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-networkx</test_depend>
  <test_depend>rostest</test_depend>
</package>
