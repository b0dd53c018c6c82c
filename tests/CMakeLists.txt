find_package(GTest REQUIRED)
include(GoogleTest)
# The Debian Python, whose packages scripts/install-deps.sh installs (python3-pytest, ...), rather
# than another python3 that comes first on PATH (a pyenv shim has none of them).
find_program(BASEREACT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BASEREACT_PYTHON)
  find_program(BASEREACT_PYTHON python3 REQUIRED)
endif()

# One test executable per room (tests/ROOM/*_test.cc -> tests_ROOM), its tests labelled ROOM:
# `ctest -L realism` runs what a change to src/realism needs. The shared helpers sit in tests/
# (fixture.h, cli_util.h, momentum_check.h, child_process.{h,cc}: the one place tests create,
# signal and wait for processes) and test_main.cc (the built-in strategies registered, then
# GoogleTest), built once into basereact_test_support. Tests include them as "tests/fixture.h".
basereact_stage_room(tests ${CMAKE_CURRENT_SOURCE_DIR})
add_library(basereact_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/child_process.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cc)
target_include_directories(basereact_test_support PUBLIC ${BASEREACT_ROOMS_ROOT}/tests)
target_link_libraries(basereact_test_support PUBLIC basereact_cli GTest::gtest GTest::gmock
  util)  # util: openpty, login_tty (child_process.cc)
target_compile_definitions(basereact_test_support PUBLIC
  BASEREACT_CLI="$<TARGET_FILE:basereact>" BASEREACT_DATA_DIR="${BASEREACT_TEST_DATA_DIR}")

# Tests run in the build tree so MuJoCo never litters the sources; each test is its own ctest entry.
# FastestSweepTest (a bench of `fastest` searches, ~2-3 min) is labelled `reproduce` like
# DocsTablesFresh below (only: a second label does not pass through gtest_discover_tests): the
# sanitized suite skips it.
foreach(room sys settings model realism sim station compose io optim planners assembly render app)
  file(GLOB room_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*_test.cc)
  add_executable(tests_${room} ${room_tests})
  target_link_libraries(tests_${room} PRIVATE basereact_test_support)
  add_dependencies(tests_${room} basereact)
  gtest_discover_tests(tests_${room} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
    TEST_FILTER "-FastestSweepTest.*" PROPERTIES TIMEOUT 600 LABELS ${room})
endforeach()
gtest_discover_tests(tests_assembly WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
  TEST_FILTER "FastestSweepTest.*" PROPERTIES TIMEOUT 900 LABELS reproduce)

# Every model also loads in MuJoCo's own tool (libmujoco-samples).
file(GLOB MODEL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/*.xml)
foreach(model ${MODEL_FILES})
  get_filename_component(name ${model} NAME_WE)
  add_test(NAME MujocoTestXml.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_testxml.sh ${model})
endforeach()

# The compensated model variants are generated: fail when they are out of date.
add_test(NAME GeneratedModelsUpToDate
  COMMAND python3 ${CMAKE_SOURCE_DIR}/models/generate_variants.py --check)

# What the build cannot see (scripts/check-layers.sh): no include climbs out of its room by a
# relative path.
add_test(NAME LayeringHolds COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layers.sh)

# The tables docs/ quotes from `basereact reproduce` are fresh (144 runs, ~30 s). Labelled
# `reproduce`: the sanitized suite skips it (5x slower there, and local's chaotic runs may round
# differently at -O1).
add_test(NAME DocsTablesFresh
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_tables.sh $<TARGET_FILE:basereact> ${CMAKE_SOURCE_DIR})
set_tests_properties(DocsTablesFresh PROPERTIES LABELS reproduce TIMEOUT 600)

# report.html in headless Chromium (tests/report_browser.sh: a small bench with figures, then
# scripts/report-browser.mjs). Labelled `browser`; it fails, not skips, without the browser (CI
# installs it: scripts/install-deps.sh).
add_test(NAME ReportBrowser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh $<TARGET_FILE:basereact> ${CMAKE_SOURCE_DIR})
set_tests_properties(ReportBrowser PROPERTIES LABELS browser TIMEOUT 300)

# The report generators (python/basereact/reports, docs/reports.md) on the fixture benches of
# python/tests/fixtures (pytest; Debian's python3-pytest). pytest exits non-zero (5) when it
# collects no test, and --strict-markers refuses an unknown mark: neither passes silently.
add_test(NAME PythonReports
  COMMAND ${BASEREACT_PYTHON} -m pytest -q -p no:cacheprovider --strict-markers ${CMAKE_SOURCE_DIR}/python/tests)

# The Python module basereact (cmake/python.cmake, docs/python.md), from the build tree: pytest of
# python/module_tests (runs, errors, lists, Python planners against the C++ ones, Ctrl-C), and
# the example notebook executed headless (jupyter nbconvert; Debian's jupyter-nbconvert,
# python3-ipykernel, python3-pandas, python3-matplotlib). Label python.
if(BASEREACT_PYTHON_MODULE)
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "BASEREACT_CLI=$<TARGET_FILE:basereact>"
    "PATH=/usr/bin:$ENV{PATH}")
  add_test(NAME PythonModule
    COMMAND ${BASEREACT_PYTHON} -m pytest -q -p no:cacheprovider --strict-markers
      ${CMAKE_SOURCE_DIR}/python/module_tests)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/notebook)
  set_tests_properties(PythonModule PROPERTIES ENVIRONMENT "${python_env}"
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/notebook LABELS python TIMEOUT 600)
  # a copy executed in place in BUILD/notebook (the kernel's directory: its runs go there)
  add_test(NAME PythonNotebook
    COMMAND bash -c "cp \"$1\" study.ipynb && \"$0\" -m nbconvert --to notebook --execute --inplace --ExecutePreprocessor.timeout=600 study.ipynb"
      ${BASEREACT_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/study.ipynb)
  set_tests_properties(PythonNotebook PROPERTIES ENVIRONMENT "${python_env}"
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/notebook LABELS python TIMEOUT 600)
endif()
set_tests_properties(PythonReports PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;BASEREACT_CLI=$<TARGET_FILE:basereact>"
  LABELS reports TIMEOUT 120)

# An include that goes up fails the build (cmake/rooms.cmake): probes compiled with one room's usage
# requirements alone, built by tests/layering/probe.sh only (EXCLUDE_FROM_ALL).
foreach(probe model_includes_sim:model planners_includes_io:planners sim_includes_below:sim)
  string(REPLACE ":" ";" probe ${probe})
  list(GET probe 0 file)
  list(GET probe 1 room)
  add_library(layering_probe_${file} OBJECT EXCLUDE_FROM_ALL
    ${CMAKE_CURRENT_SOURCE_DIR}/layering/${file}.cc)
  target_link_libraries(layering_probe_${file} PRIVATE basereact_${room})
endforeach()
add_test(NAME LayeringEnforcedByBuild
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/probe.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(LayeringEnforcedByBuild PROPERTIES LABELS layering TIMEOUT 300)
