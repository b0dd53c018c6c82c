# A planner written outside the basereact tree, built against the installed package:
#   cmake -S examples/my_planner -B build-my -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-my
#   build-my/my_planner bench example1 --planners my-planner,unoptimized,pseudoinverse
cmake_minimum_required(VERSION 3.22)
project(my_planner LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(basereact 0.1 REQUIRED)
add_executable(my_planner my_planner.cc)
target_link_libraries(my_planner PRIVATE basereact::cli)
