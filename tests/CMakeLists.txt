cmake_minimum_required(VERSION 3.10)
project(nifti_integration_tests)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib nifti_msgs)

catkin_python_setup()

catkin_package()

include_directories(include ${catkin_INCLUDE_DIRS})

# ROS-free graph checks used by the smoke nodelet.
add_library(${PROJECT_NAME}_graph_check src/graph_check.cpp)
add_dependencies(${PROJECT_NAME}_graph_check ${catkin_EXPORTED_TARGETS})

# The smoke-test nodelet: relays a TopologicalGraph with its consistency checked.
add_library(${PROJECT_NAME}_nodelets src/graph_relay_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_graph_check ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

catkin_install_python(PROGRAMS scripts/graph_talker.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_graph_check_test gtest/graph_check_test.cpp)
  target_link_libraries(${PROJECT_NAME}_graph_check_test ${PROJECT_NAME}_graph_check ${catkin_LIBRARIES})
  add_rostest(integration/smoke.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  add_rostest(integration/ground_truth_isolation.test)
endif()
