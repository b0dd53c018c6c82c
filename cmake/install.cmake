# The installable package: `cmake --install build --prefix P` puts
#   P/include/basereact/...      the public headers (BASEREACT_PUBLIC_HEADERS; docs/own-planner.md)
#   P/lib/libbasereact_*.a       the rooms (basereact::sys, ::settings, ::model, ... ; docs/layout.md);
#                                basereact::basereact (basereact_lib: every room a planner needs),
#                                basereact::render, basereact::cli (basereact::Main, app/main.h)
#   P/bin/basereact              the command line
#   P/share/basereact/           models/ and scenarios/ (sys/build_info.h: DataDirectory)
#   P/lib/cmake/basereact/       basereactConfig.cmake, its version file and the targets
# A program built against it: find_package(basereact) then link basereact::cli (its own planners
# and Main) or basereact::basereact (the library alone). Included from the top CMakeLists.txt.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The public headers: what a planner written outside the tree needs (the planner interface, its
# rollouts and settings, the registry, Main) and everything they include. scripts/check-docs.sh
# runs Doxygen over exactly these (every member documented).
set(BASEREACT_PUBLIC_HEADERS
  app/main.h
  model/arm.h sys/build_info.h planners/cancellation.h model/compensator.h model/dynamics.h
  model/joint_plan.h model/kinematics.h model/model.h model/planner.h model/reaction.h
  model/reaction_model.h model/redundancy.h model/rollout.h settings/registry.h settings/settings.h
  model/trajectory.h sys/errors.h
  planners/planners.h planners/compensated.h planners/pseudoinverse/pseudoinverse.h)
foreach(header ${BASEREACT_PUBLIC_HEADERS})
  get_filename_component(dir ${header} DIRECTORY)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/${header})
    set(file ${CMAKE_SOURCE_DIR}/src/${header})
  else()
    set(file ${CMAKE_SOURCE_DIR}/${header})
  endif()
  install(FILES ${file} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/basereact/${dir})
endforeach()

# Users write <basereact/model/planner.h>; the headers include each other as "model/planner.h".
get_property(BASEREACT_ROOM_TARGETS GLOBAL PROPERTY BASEREACT_ROOM_TARGETS)
foreach(target ${BASEREACT_ROOM_TARGETS})
  target_include_directories(${target} PUBLIC
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/basereact>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  string(REPLACE "basereact_" "" room ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${room})
endforeach()
set_target_properties(basereact_lib PROPERTIES EXPORT_NAME basereact)
set_target_properties(basereact_cli PROPERTIES EXPORT_NAME cli)

install(TARGETS ${BASEREACT_ROOM_TARGETS} basereact_lib EXPORT basereactTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS basereact RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/models ${CMAKE_SOURCE_DIR}/scenarios
  DESTINATION ${CMAKE_INSTALL_DATADIR}/basereact)

set(BASEREACT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/basereact)
install(EXPORT basereactTargets NAMESPACE basereact:: DESTINATION ${BASEREACT_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/basereactConfig.cmake.in
  ${CMAKE_BINARY_DIR}/basereactConfig.cmake INSTALL_DESTINATION ${BASEREACT_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/basereactConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/basereactConfig.cmake
  ${CMAKE_BINARY_DIR}/basereactConfigVersion.cmake DESTINATION ${BASEREACT_CMAKE_DIR})
