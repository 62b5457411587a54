# Local planner configuration (schema: docs/configuration.md), loaded by the launch files into
# ~config of local_planner_node, and by `burrow replay --config`.
local_planner:
  planning_frame: odometry
  cloud: {crop: false}
planner:
  kind: motion_primitives
