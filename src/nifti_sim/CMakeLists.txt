cmake_minimum_required(VERSION 3.10)
project(nifti_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_world_model
)

include_directories(include)

# ROS-free kernels: laser ray casting and panorama rendering.
add_library(${PROJECT_NAME}_world_model src/world_model.cpp src/panorama_renderer.cpp)
set_target_properties(${PROJECT_NAME}_world_model PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Python module nifti_sim._kernels, placed beside the package's devel-space __init__.py.
pybind11_add_module(_kernels src/python_bindings.cpp)
target_link_libraries(_kernels PRIVATE ${PROJECT_NAME}_world_model)
set_target_properties(_kernels PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})

catkin_install_python(PROGRAMS scripts/sim_node.py scripts/teleop.py scripts/make_worlds.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS _kernels LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS ${PROJECT_NAME}_world_model
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_world_model_test test/gtest/world_model_test.cpp)
  target_link_libraries(${PROJECT_NAME}_world_model_test ${PROJECT_NAME}_world_model)
  add_rostest(test/rostest/sim.test DEPENDENCIES _kernels)
endif()
