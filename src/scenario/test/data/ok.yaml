# Two tiny environments that succeed: exit code 0.
name: cli_ok
defaults:
  timeout_s: 10
  success_margin_m: 1.0
  vehicle: {body: {radius_m: 0.25}}
  lidar: {azimuth_steps: 360}
environments:
  - name: short_corridor
    generator: {type: corridor, width_m: 2.0, length_m: 6.0}
    modes: [ground, aerial]
