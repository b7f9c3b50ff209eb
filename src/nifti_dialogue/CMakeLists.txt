cmake_minimum_required(VERSION 3.10)
project(nifti_dialogue)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

# DEVTMP: only the scripts that exist yet
set(_scripts)
foreach(s dialogue_node.py speech_node.py voice_node.py interpret recognize console operator_script)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${s})
    list(APPEND _scripts scripts/${s})
  endif()
endforeach()
if(_scripts)
catkin_install_python(PROGRAMS ${_scripts} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
install(DIRECTORY config test/data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/dialogue_sim.test)
  add_rostest(test/rostest/dialogue_sim.test)
  endif()
endif()
