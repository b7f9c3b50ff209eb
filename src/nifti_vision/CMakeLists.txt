cmake_minimum_required(VERSION 3.10)
project(nifti_vision)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib geometry_msgs visualization_msgs
  diagnostic_msgs nav_msgs nifti_msgs)
find_package(Eigen3 REQUIRED)
# pluginlib's dependencies find Python3 with the interpreter only; pybind11 then needs its development part.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_localizer
  CATKIN_DEPENDS roscpp nodelet geometry_msgs visualization_msgs diagnostic_msgs nav_msgs nifti_msgs
)

include_directories(include ${EIGEN3_INCLUDE_DIR})

# ROS-free core: greedy RANSAC localization from bearings and the persistent object map.
add_library(${PROJECT_NAME}_localizer src/bearing_localizer.cpp)
set_target_properties(${PROJECT_NAME}_localizer PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Python module nifti_vision._localizer, beside the package's devel-space __init__.py.
pybind11_add_module(_localizer src/localizer_bindings.cpp)
target_link_libraries(_localizer PRIVATE ${PROJECT_NAME}_localizer)
set_target_properties(_localizer PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})

# Nodelet nifti_vision/LocalizerNodelet.
add_library(${PROJECT_NAME}_nodelets src/localizer_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_localizer ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

install(TARGETS _localizer LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS ${PROJECT_NAME}_localizer ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/detector_node.py scripts/object_graph_node.py scripts/detect_cars
  scripts/train_car_detector DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rostest/vision_sim.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  catkin_add_gtest(${PROJECT_NAME}_localizer_test test/gtest/bearing_localizer_test.cpp)
  target_link_libraries(${PROJECT_NAME}_localizer_test ${PROJECT_NAME}_localizer)
endif()
