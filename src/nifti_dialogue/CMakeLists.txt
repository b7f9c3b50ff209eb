cmake_minimum_required(VERSION 3.10)
project(nifti_dialogue)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

catkin_install_python(PROGRAMS
  scripts/dialogue_node.py scripts/speech_node.py scripts/voice_node.py scripts/operator_script_node.py
  scripts/interpret scripts/recognize scripts/console
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rostest/dialogue_sim.test)
endif()
