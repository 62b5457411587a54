# A short corridor for the ROS integration tests and the simulation launch file: the sim node
# drives the local planner node through it, and `burrow sim --record` writes it as a bag that
# `burrow replay --config ros/config/local_planner.yaml` must reproduce decision for decision.
name: ros_corridor
seed: 1
defaults:
  timeout_s: 40
  success_margin_m: 1.0
  vehicle:
    body: {radius_m: 0.25}
  # The same planner configuration as local_planner.yaml (the runner would otherwise add wheel
  # crop boxes that the planner node does not have).
  planner:
    local_planner:
      cloud: {crop: false}
environments:
  - name: short_corridor
    generator: {type: corridor, width_m: 2.0, length_m: 12.0}
    modes: [ground]
