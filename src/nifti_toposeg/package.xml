<?xml version="1.0"?>
<package format="2">
  <name>nifti_toposeg</name>
  <version>0.1.0</version>
  <description>Topological segmentation of the occupancy grid: a C++ nodelet down-samples /map into nodes and
    detects change; a Python node runs incremental spectral clustering (Brunskill et al. 2007, Liu et al. 2011)
    with stable region ids and publishes the region graph, the label map and rviz markers. The core is
    ROS-free (segment_map runs it on map images).</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>nifti_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>nifti_sim</test_depend>
  <test_depend>nifti_slam</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
