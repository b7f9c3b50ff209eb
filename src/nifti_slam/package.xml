<?xml version="1.0"?>
<package format="2">
  <name>nifti_slam</name>
  <version>0.1.0</version>
  <description>Rao-Blackwellized particle filter grid SLAM (MRPT CMetricMapBuilderRBPF, Grisetti optimal
    proposal) as a ROS node publishing /map and map->odom; offline CARMEN log runner and the Kummerle
    relative-pose error tool.</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>nifti_msgs</depend>
  <depend>libmrpt-dev</depend>
  <depend>libopencv-dev</depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>nifti_sim</test_depend>
</package>
