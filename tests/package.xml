<?xml version="1.0"?>
<package format="2">
  <name>nifti_integration_tests</name>
  <version>0.1.0</version>
  <description>Cross-package integration tests and benchmarks of the NIFTi stack, and the workspace smoke
    test (nodelet manager + C++ nodelet + Python node exchanging nifti_msgs).</description>
  <maintainer email="dev@nifti.invalid">NIFTi developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>nifti_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>nifti_sim</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
