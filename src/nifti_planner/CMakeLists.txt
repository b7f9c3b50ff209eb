cmake_minimum_required(VERSION 3.10)
project(nifti_planner)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

catkin_install_python(PROGRAMS scripts/rsn_node.py scripts/rrn_node.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY ../../eclipse/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/eclipse)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rostest/planner_sim.test)
  add_rostest(test/rostest/approach_sim.test)
endif()
