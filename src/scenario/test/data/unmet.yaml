# The corridor succeeds but the file expects a collision: exit code 1.
name: cli_unmet
defaults: {timeout_s: 10, success_margin_m: 1.0, lidar: {azimuth_steps: 360}}
environments:
  - name: short_corridor
    generator: {type: corridor, width_m: 2.0, length_m: 6.0}
    modes: [ground]
    expected: collided
