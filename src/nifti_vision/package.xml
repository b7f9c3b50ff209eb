<?xml version="1.0"?>
<package format="2">
  <name>nifti_vision</name>
  <version>0.1.0</version>
  <description>Vision of the NIFTi robot: a category car detector (HOG + linear SVM trained on simulator
    renders), an online learnable fern detector, bearing rays in the map frame, greedy RANSAC 3D localization
    of objects from many bearings (C++ nodelet) and approach nodes added to the topological graph.</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>nifti_msgs</depend>
  <build_depend>eigen</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>nifti_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>nifti_slam</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
