# A short hybrid run for the bag test: a tunnel closed by a floor-standing barrier, passed only by
# flying over it (roll, take off, fly, land, roll). `burrow sim --record` writes it as a bag that
# `burrow replay --config ros/config/local_planner.yaml` must reproduce decision for decision,
# with the goals and mobility modes the mid-level planner gave the local planner along the way.
name: ros_hybrid
seed: 1
defaults:
  timeout_s: 40
  stuck_time_s: 2
  success_margin_m: 1.0
  vehicle:
    body: {radius_m: 0.25}
  # The same planner configuration as local_planner.yaml (see sim_corridor.yaml).
  planner:
    local_planner:
      cloud: {crop: false}
environments:
  - name: short_barrier
    generator: {type: barrier_tunnel, corridor: {length_m: 10.0}, barrier_x_m: 4.0}
    modes: [hybrid]
