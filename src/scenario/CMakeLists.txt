# The multiple-environment runner of the unit-test simulator (thesis §9.3): scenario structs,
# the fixed-step loop, results JSON and the HTML/PNG report. No YAML here (burrow::config reads it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)  # the report's replay data (zlib1g-dev comes with libcairo2-dev)

burrow_add_module(scenario
  SOURCES src/scenario.cpp src/runner.cpp src/report.cpp src/trace.cpp
          src/batch.cpp src/results_merge.cpp src/explore_run.cpp src/run_estimator.cpp
  PUBLIC_DEPS burrow::planning burrow::mapping burrow::mobility burrow::navigation burrow::terrain burrow::sim burrow::exploration
              burrow::vehicle burrow::mission burrow::control burrow::estimation
              Threads::Threads
  PRIVATE_DEPS PkgConfig::CAIRO nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB)

# The report's style, viewer markup and script (assets/), inlined into index.html.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css BURROW_REPORT_CSS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.html BURROW_REPORT_VIEWER)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js BURROW_REPORT_JS)
configure_file(src/report_assets.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/burrow/scenario/report_assets.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             assets/report.css assets/viewer.html assets/report.js)
target_include_directories(burrow_scenario PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

foreach(unit IN ITEMS runner runner_meshes report trace batch results_merge explore_run run_estimator)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/${unit}_test.cpp)
    burrow_add_test(scenario_${unit}_test SOURCES test/${unit}_test.cpp LIBS burrow::scenario)
    if(TARGET scenario_${unit}_test)
      target_compile_definitions(scenario_${unit}_test PRIVATE
        BURROW_SCENARIO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
    endif()
  endif()
endforeach()

if(TARGET scenario_run_estimator_test)  # tests the private run_estimator.hpp
  target_include_directories(scenario_run_estimator_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

if(TARGET scenario_report_test)
  target_link_libraries(scenario_report_test PRIVATE PkgConfig::CAIRO ZLIB::ZLIB
                                                     nlohmann_json::nlohmann_json)
endif()

# The report's replay in headless Chromium (docs/report.md): skipped (exit 77) with a message
# where Debian's `chromium` is not installed; scripts/install-deps.sh installs it.
if(BURROW_BUILD_APPS AND BURROW_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME scenario_report_browser
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/report_browser_test.py
            --burrow $<TARGET_FILE:burrow> --scenario ${CMAKE_CURRENT_SOURCE_DIR}/test/data/ok.yaml
            --out ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
  set_tests_properties(scenario_report_browser PROPERTIES LABELS browser TIMEOUT 300
                       SKIP_RETURN_CODE 77)
endif()

# End-to-end checks of `burrow sim` exit codes on small scenario files.
if(BURROW_BUILD_APPS AND BURROW_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  set(_data ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
  foreach(case IN ITEMS "ok.yaml:0" "unmet.yaml:1" "bad_key.yaml:2" "bad_yaml.yaml:2" "missing_mesh.yaml:2"
                        "empty_mesh.yaml:2" "nan_pose.yaml:2" "include_cycle.yaml:2")
    string(REPLACE ":" ";" _parts ${case})
    list(GET _parts 0 _file)
    list(GET _parts 1 _code)
    string(REPLACE ".yaml" "" _name ${_file})
    add_test(NAME scenario_cli_${_name}
      COMMAND ${CMAKE_COMMAND} -DBURROW=$<TARGET_FILE:burrow> -DSCENARIO=${_data}/${_file}
              -DEXPECTED=${_code} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_${_name}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
    set_tests_properties(scenario_cli_${_name} PROPERTIES TIMEOUT 300 LABELS scenario_cli)
  endforeach()
endif()

# Statistical acceptance on ten fields of the point-goal clutter suite (scenarios/poles.yaml,
# held-out seeds, with the navigator): >= 8 reach the goal (9 on the build measured), none
# collides.
if(BURROW_BUILD_APPS AND BURROW_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/data/poles_sample.yaml)
  add_test(NAME scenario_poles_sample
    COMMAND ${CMAKE_COMMAND} -DBURROW=$<TARGET_FILE:burrow>
            -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/test/data/poles_sample.yaml
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/poles_sample -DMIN_SUCCESS=8
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/poles_sample_test.cmake)
  set_tests_properties(scenario_poles_sample PROPERTIES TIMEOUT 900 LABELS scenario_cli)
endif()
# The same on six held-out members of the cave family (scenarios/caves.yaml), in every mode each
# allows: a regression bound at the measured state (2026-12-22: 14 of 16 reach the end, none
# collides; cave_051 times out flying and is stuck hybrid), not issue 15's target (>= 95 %).
if(BURROW_BUILD_APPS AND BURROW_BUILD_TESTS)
  add_test(NAME scenario_caves_sample
    COMMAND ${CMAKE_COMMAND} -DBURROW=$<TARGET_FILE:burrow>
            -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/test/data/caves_sample.yaml
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/caves_sample -DMIN_SUCCESS=14 -DMAX_COLLIDED=0
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/poles_sample_test.cmake)
  set_tests_properties(scenario_caves_sample PROPERTIES TIMEOUT 900 LABELS scenario_cli)
endif()
