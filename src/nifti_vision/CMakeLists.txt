cmake_minimum_required(VERSION 3.10)
project(nifti_vision)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()
