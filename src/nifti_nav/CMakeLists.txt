cmake_minimum_required(VERSION 3.10)
project(nifti_nav)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

catkin_install_python(PROGRAMS scripts/nav_node.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rostest/nav_sim.test)
  add_rostest(test/rostest/nav_sync.test)
  add_rostest(test/rostest/explore_sim.test)
endif()
