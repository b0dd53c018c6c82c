# The installable package: `cmake --install build --prefix P` puts
#   P/include/basereact/...      the public headers (BASEREACT_PUBLIC_HEADERS; docs/own-planner.md)
#   P/lib/libbasereact_*.a       basereact::basereact (basereact_lib), basereact::render,
#                                basereact::cli (basereact::Main, app/main.h)
#   P/bin/basereact              the command line
#   P/share/basereact/           models/ and scenarios/ (core/build_info.h: DataDirectory)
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
  core/arm.h core/build_info.h core/cancellation.h core/compensator.h core/dynamics.h
  core/joint_plan.h core/kinematics.h core/model.h core/planner.h core/reaction.h
  core/reaction_model.h core/redundancy.h core/rollout.h core/registry.h core/settings.h
  core/trajectory.h sys/errors.h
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

# Users write <basereact/core/planner.h>; the headers include each other as "core/planner.h".
foreach(target basereact_lib basereact_render basereact_cli)
  target_include_directories(${target} PUBLIC
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/basereact>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
set_target_properties(basereact_lib PROPERTIES EXPORT_NAME basereact)
set_target_properties(basereact_render PROPERTIES EXPORT_NAME render)
set_target_properties(basereact_cli PROPERTIES EXPORT_NAME cli)

install(TARGETS basereact_lib basereact_render basereact_cli EXPORT basereactTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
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
