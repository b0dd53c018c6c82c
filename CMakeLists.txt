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
find_package(tinyxml2 REQUIRED)  # MJCF editing: the truth model's actuators (core/actuation.h)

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

# ---- core library: src/sys, core, io, optim, planners, assembly (each layer above the last) ---
file(GLOB BASEREACT_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/sys/*.cc
  ${CMAKE_SOURCE_DIR}/src/core/*.cc
  ${CMAKE_SOURCE_DIR}/src/io/*.cc
  ${CMAKE_SOURCE_DIR}/src/optim/*.cc
  ${CMAKE_SOURCE_DIR}/src/assembly/*.cc
  ${CMAKE_SOURCE_DIR}/planners/*.cc
  ${CMAKE_SOURCE_DIR}/planners/*/*.cc)
configure_file(${CMAKE_SOURCE_DIR}/src/core/build_info.cc.in ${CMAKE_BINARY_DIR}/generated/build_info.cc @ONLY)
add_library(basereact_lib STATIC ${BASEREACT_SOURCES} ${CMAKE_BINARY_DIR}/generated/build_info.cc)
target_include_directories(basereact_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>)
target_link_libraries(basereact_lib PUBLIC
  mujoco::mujoco Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json
  NLopt::nlopt tinyxml2::tinyxml2)
# Tests, benchmarks and the fuzzer find the data through this; the library uses DataDirectory().
set(BASEREACT_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}")

# ---- rendering and plots: src/render (OSMesa offscreen, lodepng, gnuplot at run time) --------
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_library(LODEPNG_LIBRARY lodepng REQUIRED)
find_path(LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)
file(GLOB BASEREACT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/render/*.cc)
add_library(basereact_render STATIC ${BASEREACT_RENDER_SOURCES})
target_include_directories(basereact_render PUBLIC $<BUILD_INTERFACE:${LODEPNG_INCLUDE_DIR}>)
find_package(ZLIB REQUIRED)
target_link_libraries(basereact_render PUBLIC basereact_lib PkgConfig::OSMESA ${LODEPNG_LIBRARY} ZLIB::ZLIB)

# ---- command-line tool: the front end basereact::Main (app/main.h) and its executable ------
add_library(basereact_cli STATIC ${CMAKE_SOURCE_DIR}/src/app/main.cc ${CMAKE_SOURCE_DIR}/src/app/reproduce.cc
  ${CMAKE_SOURCE_DIR}/src/app/visuals.cc ${CMAKE_SOURCE_DIR}/src/app/bench.cc
  ${CMAKE_SOURCE_DIR}/src/app/run_matrix.cc ${CMAKE_SOURCE_DIR}/src/app/report.cc
  ${CMAKE_SOURCE_DIR}/src/app/progress.cc ${CMAKE_SOURCE_DIR}/src/app/fastest.cc)
target_link_libraries(basereact_cli PUBLIC basereact_render PRIVATE CLI11::CLI11)
add_executable(basereact ${CMAKE_SOURCE_DIR}/src/app/cli_main.cc)
target_link_libraries(basereact PRIVATE basereact_cli)

# `cmake --install build --prefix P` and find_package(basereact) (cmake/install.cmake).
include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)

# libFuzzer target (clang only; scripts/fuzz.sh): -DBASEREACT_FUZZ=ON with
# BASEREACT_SANITIZE=address,undefined,fuzzer-no-link.
option(BASEREACT_FUZZ "Build the libFuzzer target fuzz/scenario_fuzzer" OFF)
if(BASEREACT_FUZZ)
  add_executable(scenario_fuzzer ${CMAKE_SOURCE_DIR}/fuzz/scenario_fuzzer.cc)
  target_link_libraries(scenario_fuzzer PRIVATE basereact_render)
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
