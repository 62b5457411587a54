# Mid-level planner configuration of mid_level_planner_node: the `hybrid:` section of a scenario
# file (schema: docs/scenarios.md "Hybrid runs"; every key optional, these are the defaults the
# simulator's hybrid runs use). Loaded by the launch files into ~config (or give ~config_file).
hybrid:
  replan_period_s: 1.0
  map_insert_period_s: 0.5
  waypoint_lookahead_m: 1.5
  takeoff_lookahead_m: 3.0
  landing_lookahead_m: 5.0
  no_path_stuck_s: 5.0
  use_terrain: true
