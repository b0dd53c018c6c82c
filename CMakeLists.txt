cmake_minimum_required(VERSION 3.22)
project(basereact VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BASEREACT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BASEREACT_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Debian 12 packages only (see scripts/install-deps.sh).
find_package(mujoco 2.2.2 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(tinyxml2 REQUIRED)  # MJCF editing: the truth model's actuators (realism/actuation.h)

# The commit a binary was built from, recorded in every run summary.
execute_process(
  COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE BASEREACT_GIT_SHA
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BASEREACT_GIT_SHA)
  set(BASEREACT_GIT_SHA "unknown")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitizers (CI's second build, scripts/sanitize.sh): e.g. -DBASEREACT_SANITIZE=address,undefined.
set(BASEREACT_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list for every target (empty: none)")
if(BASEREACT_SANITIZE)
  add_compile_options(-fsanitize=${BASEREACT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${BASEREACT_SANITIZE})
endif()

# The Python module's option (cmake/python.cmake): with it, every room is position-independent.
set(BASEREACT_PYTHON_STAGE options)
include(${CMAKE_SOURCE_DIR}/cmake/python.cmake)

# ---- the rooms (cmake/rooms.cmake, docs/layout.md), lowest first -----------------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_library(LODEPNG_LIBRARY lodepng REQUIRED)
find_path(LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)
find_package(ZLIB REQUIRED)
include(${CMAKE_SOURCE_DIR}/cmake/rooms.cmake)
set(src ${CMAKE_SOURCE_DIR}/src)

# The commit and the data directory, generated so that a new commit recompiles one file.
configure_file(${src}/sys/build_info.cc.in ${CMAKE_BINARY_DIR}/generated/build_info.cc @ONLY)
basereact_room(sys DIR ${src}/sys SOURCES ${CMAKE_BINARY_DIR}/generated/build_info.cc)
basereact_room(settings DIR ${src}/settings USES sys LIBS tomlplusplus::tomlplusplus fmt::fmt)
basereact_room(model DIR ${src}/model USES sys LIBS mujoco::mujoco Eigen3::Eigen fmt::fmt)
basereact_room(realism DIR ${src}/realism USES model settings LIBS tinyxml2::tinyxml2)
basereact_room(sim DIR ${src}/sim USES realism model)
basereact_room(station DIR ${src}/station USES sim model LIBS nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
basereact_room(compose DIR ${src}/compose USES model LIBS tinyxml2::tinyxml2)
basereact_room(io DIR ${src}/io USES compose station sim realism settings
  LIBS nlohmann_json::nlohmann_json)
basereact_room(optim DIR ${src}/optim USES model LIBS NLopt::nlopt)
basereact_room(planners DIR ${CMAKE_SOURCE_DIR}/planners USES optim realism settings)
basereact_room(assembly DIR ${src}/assembly USES io station sim realism settings)
# OSMesa is loaded when the first renderer is made (render/offscreen.cc), not linked: a process
# that renders nothing never loads it, nor the LLVM it pulls in. Its header only, here.
basereact_room(render DIR ${src}/render USES io station sim
  LIBS ${LODEPNG_LIBRARY} ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_include_directories(basereact_render PRIVATE ${LODEPNG_INCLUDE_DIR} ${OSMESA_INCLUDE_DIRS})
basereact_room(app DIR ${src}/app TARGET basereact_cli EXCLUDE cli_main.cc
  USES assembly planners render LIBS CLI11::CLI11)

# basereact::basereact: every room but render and app (the library a planner needs).
add_library(basereact_lib INTERFACE)
target_link_libraries(basereact_lib INTERFACE basereact_assembly basereact_planners)
# Tests, benchmarks and the fuzzer find the data through this; the library uses DataDirectory().
set(BASEREACT_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}")

# ---- the command line: basereact::Main (app/main.h) and its executable ------------------------
add_executable(basereact ${src}/app/cli_main.cc)
target_link_libraries(basereact PRIVATE basereact_cli)

# ---- the Python module basereact._core (cmake/python.cmake, docs/python.md) ------------------
set(BASEREACT_PYTHON_STAGE module)
include(${CMAKE_SOURCE_DIR}/cmake/python.cmake)

# `cmake --install build --prefix P` and find_package(basereact) (cmake/install.cmake).
include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)

# libFuzzer target (clang only; scripts/fuzz.sh): -DBASEREACT_FUZZ=ON with
# BASEREACT_SANITIZE=address,undefined,fuzzer-no-link.
option(BASEREACT_FUZZ "Build the libFuzzer target fuzz/scenario_fuzzer" OFF)
if(BASEREACT_FUZZ)
  add_executable(scenario_fuzzer ${CMAKE_SOURCE_DIR}/fuzz/scenario_fuzzer.cc)
  target_link_libraries(scenario_fuzzer PRIVATE basereact_lib basereact_render)
  target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(scenario_fuzzer PRIVATE BASEREACT_DATA_DIR="${BASEREACT_TEST_DATA_DIR}")
endif()

if(BASEREACT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BASEREACT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
