find_package(GTest REQUIRED)
include(GoogleTest)
# The Debian Python, whose packages scripts/install-deps.sh installs (python3-pytest, ...), rather
# than another python3 that comes first on PATH (a pyenv shim has none of them).
find_program(BASEREACT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BASEREACT_PYTHON)
  find_program(BASEREACT_PYTHON python3 REQUIRED)
endif()

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# report.cc: the page's generator, from the app layer (report_test.cc)
# child_process.cc: the one place tests create, signal and wait for processes; test_main.cc: the
# built-in strategies registered, then GoogleTest. The app layer (report_test.cc: the page's
# generator) comes linked from basereact_cli, not compiled again.
add_executable(basereact_tests ${TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/child_process.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cc)
target_link_libraries(basereact_tests PRIVATE basereact_cli GTest::gtest GTest::gmock
  util)  # util: openpty, login_tty (child_process.cc)
target_compile_definitions(basereact_tests PRIVATE
  BASEREACT_CLI="$<TARGET_FILE:basereact>" BASEREACT_DATA_DIR="${BASEREACT_TEST_DATA_DIR}")
add_dependencies(basereact_tests basereact)
# Tests run in the build tree so MuJoCo never litters the sources; each test is its own ctest entry.
# FastestSweepTest (a bench of `fastest` searches, ~2-3 min) is labelled `reproduce` like
# DocsTablesFresh below: the sanitized suite skips it.
gtest_discover_tests(basereact_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
  TEST_FILTER "-FastestSweepTest.*" PROPERTIES TIMEOUT 600)
gtest_discover_tests(basereact_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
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

# The include layers (sys, core, io, planners, assembly, then render and app): nothing runs up.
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
set_tests_properties(PythonReports PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python;BASEREACT_CLI=$<TARGET_FILE:basereact>"
  LABELS reports TIMEOUT 120)
