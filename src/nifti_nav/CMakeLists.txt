cmake_minimum_required(VERSION 3.10)
project(nifti_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_grid_search
)

include_directories(include)

# ROS-free grid search (A*), used by nifti_nav.planner through nifti_nav._search.
add_library(${PROJECT_NAME}_grid_search src/grid_astar.cpp)
set_target_properties(${PROJECT_NAME}_grid_search PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Python module nifti_nav._search, placed beside the package's devel-space __init__.py.
pybind11_add_module(_search src/python_bindings.cpp)
target_link_libraries(_search PRIVATE ${PROJECT_NAME}_grid_search)
set_target_properties(_search PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})

catkin_install_python(PROGRAMS scripts/nav_node.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS _search LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS ${PROJECT_NAME}_grid_search
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_grid_astar_test test/gtest/grid_astar_test.cpp)
  target_link_libraries(${PROJECT_NAME}_grid_astar_test ${PROJECT_NAME}_grid_search)
  add_rostest(test/rostest/nav_sim.test DEPENDENCIES _search)
  add_rostest(test/rostest/nav_sync.test DEPENDENCIES _search)
  add_rostest(test/rostest/explore_sim.test DEPENDENCIES _search)
endif()
