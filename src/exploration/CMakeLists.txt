find_package(octomap REQUIRED)

burrow_add_module(exploration
  SOURCES src/frontiers.cpp src/frontier_planner.cpp src/exploration_map.cpp src/battery.cpp
          src/mission_state_machine.cpp src/explorer.cpp src/frontier_views.cpp
          src/goal_watchdog.cpp
  PUBLIC_DEPS burrow::core burrow::mapping burrow::vehicle
  PRIVATE_DEPS octomap octomath)
# OctoMap's inline iterators trip -Wnull-dereference at -O2.
set_source_files_properties(src/exploration_map.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

burrow_add_test(frontiers_test SOURCES test/frontiers_test.cpp LIBS burrow::exploration)
burrow_add_test(frontier_planner_test SOURCES test/frontier_planner_test.cpp LIBS burrow::exploration)
burrow_add_test(frontier_views_test SOURCES test/frontier_views_test.cpp LIBS burrow::exploration)
burrow_add_test(battery_test SOURCES test/battery_test.cpp LIBS burrow::exploration)
burrow_add_test(mission_state_machine_test SOURCES test/mission_state_machine_test.cpp
                LIBS burrow::exploration)
burrow_add_test(exploration_map_test SOURCES test/exploration_map_test.cpp LIBS burrow::exploration)
burrow_add_test(explorer_test SOURCES test/explorer_test.cpp LIBS burrow::exploration)
burrow_add_test(goal_watchdog_test SOURCES test/goal_watchdog_test.cpp LIBS burrow::exploration)
