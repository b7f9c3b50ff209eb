cmake_minimum_required(VERSION 3.10)
project(nifti_slam)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp tf2 tf2_ros tf2_geometry_msgs nav_msgs sensor_msgs geometry_msgs
  std_msgs std_srvs nifti_msgs)
find_package(mrpt-slam REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-obs REQUIRED)
find_package(mrpt-poses REQUIRED)
find_package(mrpt-config REQUIRED)
find_package(mrpt-random REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS roscpp tf2_ros nav_msgs sensor_msgs geometry_msgs std_srvs nifti_msgs
)

include_directories(include ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# ROS-free core: RBPF SLAM over MRPT.
add_library(${PROJECT_NAME}_core src/rbpf_slam.cpp)
target_link_libraries(${PROJECT_NAME}_core mrpt::slam mrpt::maps mrpt::obs mrpt::poses mrpt::config mrpt::random
  ${OpenCV_LIBS})

# Offline: a CARMEN log through the same core.
add_executable(carmen_slam tools/carmen_slam.cpp)
target_link_libraries(carmen_slam ${PROJECT_NAME}_core)

# The ROS node.
add_executable(slam_node src/slam_node.cpp)
target_link_libraries(slam_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(slam_node ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core carmen_slam slam_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
catkin_install_python(PROGRAMS scripts/relation_error.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/gtest/rbpf_slam_test.cpp)
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core)
  add_rostest(test/rostest/slam_sim.test)
endif()
