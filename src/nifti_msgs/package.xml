<?xml version="1.0"?>
<package format="2">
  <name>nifti_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions shared by the NIFTi exploration stack:
    topological graph, vision detections and objects, planner tasks and plans, dialogue turns.</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>actionlib_msgs</depend>
</package>
