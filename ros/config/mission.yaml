# mission_node's exploration (loaded into the node's private namespace by the launch files).
# Every key is optional; the values shown are the defaults of burrow::exploration's parameter
# structs (docs/mission.md), SI units.
config:                   # read by burrow::config (the keys of a scenario file's `vehicle:`)
  vehicle:
    energy: {rolling_power_w: 16.01, rolling_power_per_mps_w: 1.532, hover_power_w: 358.9,
             flying_power_per_mps_w: 0.1723, climb_power_per_mps_w: 15.32, idle_power_w: 40.0}
battery:
  capacity_j: 360000.0    # 100 Wh
  initial_fraction: 1.0
explorer:
  map: {resolution_m: 0.4, max_range_m: 15.0}
  score: {gain_range_m: 8.0, gain_weight_per_m3: 1.0, cost_weight: 1.0, energy_weight_per_kj: 1.0}
  return: {safety_factor: 1.5, reserve_j: 20000.0}
  replan_period_s: 1.0
rate_hz: 2.0              # decisions per second
goal_timeout_s: 10.0      # a frontier goal the vehicle stays within 4 m of this long is abandoned
