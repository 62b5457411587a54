find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Option validators, the output-directory check and the SIGINT/SIGTERM flag of the subcommands
# (not installed; also linked by the tests below).
add_library(burrow_cli_support STATIC burrow/option_checks.cpp burrow/output_directory.cpp
                                      burrow/interrupt.cpp)
target_link_libraries(burrow_cli_support PUBLIC CLI11::CLI11 fmt::fmt PRIVATE burrow_warnings)
target_compile_features(burrow_cli_support PUBLIC cxx_std_23)

add_executable(burrow burrow/main.cpp burrow/demo_command.cpp)
target_link_libraries(burrow PRIVATE burrow::planning burrow::config burrow_cli_support CLI11::CLI11 fmt::fmt burrow_warnings)

# Subcommands owned by later modules are compiled in when their module exists.
if(TARGET burrow::terrain AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/terrain_command.cpp)
  target_sources(burrow PRIVATE burrow/terrain_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::terrain burrow::terrain_report)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_TERRAIN=1)
endif()
if(TARGET burrow::meshing AND TARGET burrow::io AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/mesh_command.cpp)
  target_sources(burrow PRIVATE burrow/mesh_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::meshing burrow::io)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_MESH=1)
endif()
if(TARGET burrow::scenario_config AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/sim_command.cpp)
  target_sources(burrow PRIVATE burrow/sim_command.cpp burrow/merge_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::scenario burrow::scenario_config)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_SIM=1)
endif()
if(TARGET burrow::estimation AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/estimate_command.cpp)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  target_sources(burrow PRIVATE burrow/estimate_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::estimation PkgConfig::CAIRO)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_ESTIMATION=1)
endif()
if(TARGET burrow::sysid AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/sysid_command.cpp)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  target_sources(burrow PRIVATE burrow/sysid_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::sysid PkgConfig::CAIRO nlohmann_json::nlohmann_json)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_SYSID=1)
endif()
# `burrow replay` and `burrow sim --record` need the ROS adapter's simulator side (librosbag, the
# bag recorder); only when it is built.
if(TARGET burrow::ros_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/burrow/replay_command.cpp)
  target_sources(burrow PRIVATE burrow/replay_command.cpp)
  target_link_libraries(burrow PRIVATE burrow::ros_sim nlohmann_json::nlohmann_json)
  target_compile_definitions(burrow PRIVATE BURROW_HAS_ROS=1)
endif()
install(TARGETS burrow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Tests of the command line: the support library (gtest), and the binary on bad options, bad
# output directories and SIGINT / SIGTERM (scripts in burrow/test; regexes are POSIX ERE, written
# with bracket expressions instead of backslashes; @EMPTY@ is an empty argument, @OUT@ the case's
# scratch directory).
if(BURROW_BUILD_TESTS)
  burrow_add_test(cli_support_test SOURCES burrow/test/cli_support_test.cpp LIBS burrow_cli_support)
  set(_cli ${CMAKE_CURRENT_SOURCE_DIR}/burrow/test)
  function(burrow_cli_case name code regex)
    add_test(NAME cli_${name}
      COMMAND sh ${_cli}/cli_expect.sh ${code} "${regex}" ${CMAKE_CURRENT_BINARY_DIR}/cli_${name}
              $<TARGET_FILE:burrow> ${ARGN})
    set_tests_properties(cli_${name} PROPERTIES TIMEOUT 120 LABELS cli)
  endfunction()
  burrow_cli_case(demo_nan_width 2 "--width: expected a finite number [(]got 'nan'[)]"
                  demo --width nan)
  burrow_cli_case(demo_zero_height 2 "--height: must be in [[]0.1, 1000[]]" demo --height 0)
  burrow_cli_case(demo_negative_obstacle 2 "--obstacle-x: must be in [[]0, 1000[]]"
                  demo --obstacle-x -1)
  burrow_cli_case(demo_overflow_width 2 "--width: expected a finite number" demo --width 1e999)
  burrow_cli_case(demo_negative_seed 2 "--seed: must be an integer" demo --seed -1)
  if(TARGET burrow::estimation)
    # The figure's run, end to end: CSV, PNG and summary written, encoders beat the VIO-only EKF.
    add_test(NAME cli_estimate
      COMMAND sh -c "$0 estimate --out $1 --seed 3 && test -s $1/estimation.csv && test -s $1/estimation_encoders.png && grep -q encoders $1/summary.md"
              $<TARGET_FILE:burrow> ${CMAKE_CURRENT_BINARY_DIR}/cli_estimate)
    set_tests_properties(cli_estimate PROPERTIES TIMEOUT 120 LABELS cli)
    burrow_cli_case(estimate_empty_out 2 "--out: must not be empty" estimate --out @EMPTY@)
    burrow_cli_case(estimate_negative_seed 2 "--seed: must be an integer" estimate --out @OUT@ --seed -1)
  endif()
  if(TARGET burrow::sysid)
    # The thrust rating from the simulated manual flight, the step tests with their PNGs, and the
    # written log read back as a file.
    add_test(NAME cli_sysid
      COMMAND sh -c "$0 sysid --out $1 --simulated-hover-log --steps && test -s $1/hover_log.png && test -s $1/step_pitch_forward.png && test -s $1/step_heading_gravel.png && grep -q 'Thrust rating' $1/report.md && grep -q velocity_0.5 $1/report.json && $0 sysid --out $1/again --hover-log $1/hover_log.csv | grep -q 'thrust rating 0.63'"
              $<TARGET_FILE:burrow> ${CMAKE_CURRENT_BINARY_DIR}/cli_sysid)
    set_tests_properties(cli_sysid PROPERTIES TIMEOUT 120 LABELS cli)
    # A short search (exit 0 or 1: 5 evaluations per stage need not meet the specs).
    add_test(NAME cli_sysid_search
      COMMAND sh -c "$0 sysid --out $1 --search --max-evaluations 5; rc=$?; test $rc -le 1 && grep -q 'Gain search' $1/report.md && grep -q pitch_p_gain_per_s2 $1/found_gains.txt && test -s $1/step_position_2.png"
              $<TARGET_FILE:burrow> ${CMAKE_CURRENT_BINARY_DIR}/cli_sysid_search)
    set_tests_properties(cli_sysid_search PROPERTIES TIMEOUT 300 LABELS cli)
    burrow_cli_case(sysid_nothing 2 "nothing to do: give --hover-log FILE" sysid --out @OUT@)
    burrow_cli_case(sysid_missing_log 2 "--hover-log: .*none.csv: cannot open the file"
                    sysid --out @OUT@ --hover-log ${_cli}/data/none.csv)
    burrow_cli_case(sysid_nan_log 2
                    "--hover-log: .*hover_nan.csv:3: column 'thrust': expected a finite number [(]got 'nan'[)]"
                    sysid --out @OUT@ --hover-log ${_cli}/data/hover_nan.csv)
    burrow_cli_case(sysid_no_hover 2 "hover_climb.csv: no hover segment"
                    sysid --out @OUT@ --hover-log ${_cli}/data/hover_climb.csv)
    burrow_cli_case(sysid_missing_column 2 "hover_climb.csv:1: header: no column 'z'"
                    sysid --out @OUT@ --hover-log ${_cli}/data/hover_climb.csv --altitude-column z)
    burrow_cli_case(sysid_bad_max_vz 2 "--max-vz: must be in" sysid --out @OUT@ --steps --max-vz 0)
    burrow_cli_case(sysid_bad_evaluations 2 "--max-evaluations: must be an integer"
                    sysid --out @OUT@ --search --max-evaluations 0)
    burrow_cli_case(sysid_two_logs 2 "--hover-log and --simulated-hover-log exclude each other"
                    sysid --out @OUT@ --simulated-hover-log --hover-log ${_cli}/data/hover_nan.csv)
  endif()
  if(TARGET burrow::scenario)
    set(_ok ${PROJECT_SOURCE_DIR}/src/scenario/test/data/ok.yaml)
    burrow_cli_case(sim_empty_out 2 "--out: must not be empty" sim ${_ok} --out @EMPTY@)
    burrow_cli_case(sim_empty_trace 2 "--trace: must not be empty"
                    sim ${_ok} --out @OUT@ --trace @EMPTY@)
    burrow_cli_case(sim_negative_jobs 2 "--jobs: must be an integer in [[]0, 1024[]]"
                    sim ${_ok} --out @OUT@ --jobs -1)
    # A path under a regular file cannot be created (also for root): found before any run.
    burrow_cli_case(sim_out_under_a_file 2 "--out: .*cannot create the directory"
                    sim ${_ok} --out ${_ok}/sub)
    burrow_cli_case(sim_tiny_dt 2 "tiny_dt.yaml:[0-9]+: sim.dt_s: must be >= 0.0001 s.*[(]got '1e-9'[)]"
                    sim ${_cli}/data/tiny_dt.yaml --out @OUT@)
    burrow_cli_case(sim_huge_timeout 2
                    "huge_timeout.yaml:[0-9]+: environments[[]0[]].timeout_s: must be in [(]0, 3600[]] s.*[(]got '1e9'[)]"
                    sim ${_cli}/data/huge_timeout.yaml --out @OUT@)
    burrow_cli_case(sim_over_budget 2
                    "over_budget.yaml:[0-9]+: environments[[]long_[0-9]+[]].timeout_s: the timeouts of the runs up to .* add up to"
                    sim ${_cli}/data/over_budget.yaml --out @OUT@)
    burrow_cli_case(sim_fast_lidar 2
                    "fast_lidar.yaml:[0-9]+: environments[[]0[]].lidar.rate_hz: the period 1 / rate_hz = 0.005 s is shorter than sim.dt_s = 0.01 s.*[(]got '200'[)]"
                    sim ${_cli}/data/fast_lidar.yaml --out @OUT@)
    # Batch options: bad values are input errors naming the option, key and value.
    burrow_cli_case(sim_bad_seeds 2 "--seeds: expected A-B, integers with A <= B.*[(]got '5-2'[)]"
                    sim ${_ok} --out @OUT@ --seeds 5-2)
    burrow_cli_case(sim_bad_shard 2 "--shard: expected K/N with 1 <= K <= N.*[(]got '5/4'[)]"
                    sim ${_ok} --out @OUT@ --shard 5/4)
    burrow_cli_case(sim_seed_and_seeds 2 "--seed and --seeds exclude each other"
                    sim ${_ok} --out @OUT@ --seed 1 --seeds 1-2)
    burrow_cli_case(sim_set_bad_value 2
                    "--set planner.planner.kind=foo: planner.planner.kind: expected one of .*[(]got 'foo'[)]"
                    sim ${_ok} --out @OUT@ --set planner.planner.kind=foo)
    burrow_cli_case(sim_set_unknown_key 2 "--set nope=1: nope: unknown key"
                    sim ${_ok} --out @OUT@ --set nope=1)
    burrow_cli_case(sim_sweep_bad_value 2 "--sweep timeout_s=-3: timeout_s: must be in [(]0, 3600[]]"
                    sim ${_ok} --out @OUT@ --sweep timeout_s=1,-3)
    burrow_cli_case(sim_sweep_sim 2 "--sweep sim.dt_s: sim cannot be swept"
                    sim ${_ok} --out @OUT@ --sweep sim.dt_s=0.01,0.02)
    burrow_cli_case(merge_not_a_dir 2 "dirs: Directory does not exist"
                    merge ${_ok}/none --out @OUT@)
    foreach(sig IN ITEMS INT:130 TERM:143)
      string(REPLACE ":" ";" _sig ${sig})
      list(GET _sig 0 _name)
      list(GET _sig 1 _code)
      string(TOLOWER ${_name} _lower)
      add_test(NAME cli_sim_sig${_lower}
        COMMAND sh ${_cli}/sim_interrupt_test.sh $<TARGET_FILE:burrow> ${_cli}/data/interrupt.yaml
                ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_sig${_lower} ${_name} ${_code})
      set_tests_properties(cli_sim_sig${_lower} PROPERTIES TIMEOUT 300 LABELS cli)
    endforeach()
    # Batches: shards + merge == one process (label cli); the same through a real one-node
    # Slurm cluster on localhost (label slurm; skipped when slurm-wlm / munge are missing).
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
      add_test(NAME cli_merge_shards
        COMMAND sh ${_cli}/merge_test.sh $<TARGET_FILE:burrow> ${_ok}
                ${CMAKE_CURRENT_BINARY_DIR}/cli_merge_shards
                ${PROJECT_SOURCE_DIR}/scripts/slurm/same_results.py)
      set_tests_properties(cli_merge_shards PROPERTIES TIMEOUT 300 LABELS cli)
      add_test(NAME slurm_suite
        COMMAND bash ${_cli}/slurm_test.sh $<TARGET_FILE:burrow> ${_ok}
                ${CMAKE_CURRENT_BINARY_DIR}/slurm_suite ${PROJECT_SOURCE_DIR})
      set_tests_properties(slurm_suite PROPERTIES TIMEOUT 300 LABELS slurm SKIP_RETURN_CODE 77
                           RUN_SERIAL TRUE)
    endif()
  endif()
endif()
