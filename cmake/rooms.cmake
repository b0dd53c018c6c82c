# The library's rooms (docs/layout.md): one CMake library per room, each linking exactly the rooms
# below it that it uses. A room's headers are reachable only through its own include root,
# BUILD/rooms/ROOM, which holds one entry, ROOM -> the room's folder; a room's root reaches a target
# only through a room it links. So `#include "sim/runner.h"` compiles in a room that links
# basereact_sim (or a room above it) and fails with "No such file" everywhere else: an include that
# goes up fails the build (tests/layering: LayeringEnforcedByBuild). With
# -DBASEREACT_SHARED_ROOMS=ON every room is a shared library linked with --no-undefined, so a call
# that goes up (a symbol only a room above defines) fails the link too (.ci/run builds it so).
# Included from the top CMakeLists.txt.

option(BASEREACT_SHARED_ROOMS "Build every room as a shared library linked with --no-undefined" OFF)
if(BASEREACT_SHARED_ROOMS)
  set(BASEREACT_ROOM_TYPE SHARED)
else()
  set(BASEREACT_ROOM_TYPE STATIC)
endif()
set(BASEREACT_ROOMS_ROOT ${CMAKE_BINARY_DIR}/rooms)

# basereact_stage_room(NAME DIR): BUILD/rooms/NAME/NAME -> DIR, the include root of room NAME.
function(basereact_stage_room name dir)
  file(MAKE_DIRECTORY ${BASEREACT_ROOMS_ROOT}/${name})
  if(NOT EXISTS ${BASEREACT_ROOMS_ROOT}/${name}/${name})
    file(CREATE_LINK ${dir} ${BASEREACT_ROOMS_ROOT}/${name}/${name} SYMBOLIC)
  endif()
endfunction()

# basereact_room(NAME DIR dir [TARGET t] [SOURCES extra...] [EXCLUDE file...] [USES room...]
#                [LIBS imported...])
# The room NAME: the library TARGET (default basereact_NAME) of DIR's *.cc (and DIR/*/*.cc),
# its include root BUILD/rooms/NAME, linked PUBLIC to the rooms USES (their targets) and LIBS.
function(basereact_room name)
  cmake_parse_arguments(ROOM "" "DIR;TARGET" "SOURCES;EXCLUDE;USES;LIBS" ${ARGN})
  if(NOT ROOM_TARGET)
    set(ROOM_TARGET basereact_${name})
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${ROOM_DIR}/*.cc ${ROOM_DIR}/*/*.cc)
  foreach(excluded ${ROOM_EXCLUDE})
    list(REMOVE_ITEM sources ${ROOM_DIR}/${excluded})
  endforeach()
  add_library(${ROOM_TARGET} ${BASEREACT_ROOM_TYPE} ${sources} ${ROOM_SOURCES})
  basereact_stage_room(${name} ${ROOM_DIR})
  target_include_directories(${ROOM_TARGET} PUBLIC $<BUILD_INTERFACE:${BASEREACT_ROOMS_ROOT}/${name}>)
  set(rooms "")
  foreach(used ${ROOM_USES})
    list(APPEND rooms basereact_${used})
  endforeach()
  target_link_libraries(${ROOM_TARGET} PUBLIC ${rooms} ${ROOM_LIBS})
  if(BASEREACT_SHARED_ROOMS)
    set_target_properties(${ROOM_TARGET} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_link_options(${ROOM_TARGET} PRIVATE LINKER:--no-undefined)
  endif()
  set_property(GLOBAL APPEND PROPERTY BASEREACT_ROOM_TARGETS ${ROOM_TARGET})
endfunction()
