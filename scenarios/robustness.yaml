# Robustness runs of the default suite: dust with and without the dust filter, odometry dropouts
# while wall following in the gravity-aligned body frame, and sensor noise.
environments:
  # Negative control (thesis §6.3.2, the Mueller tunnel): without the filter the dust looks like
  # a wall and the vehicle never gets through.
  - name: dust_no_filter
    builtin: dusty_tunnel
    modes: [ground]
    expected: timeout
    lidar: {dual_return: true}
    planner: {local_planner: {cloud: {dust: {enabled: false}}}}
  - name: dust_filter
    builtin: dusty_tunnel
    modes: [ground, aerial]
    lidar: {dual_return: true}
    planner: {local_planner: {cloud: {dust: {enabled: true, dual_min_separation_m: 0.0,
                                             dual_neighbour_fraction: 0.0}}}}
  # Localisation lost twice for 5 s: wall following needs no position in this planning frame.
  - name: odometry_dropouts
    builtin: sinusoid_maze
    timeout_s: 120              # as the maze in default.yaml
    modes: [ground, aerial]
    odometry:
      dropouts: [{start_s: 5, end_s: 10}, {start_s: 20, end_s: 25}]
    planner: {local_planner: {planning_frame: gravity_aligned_body}}
  - name: sensor_noise
    builtin: sinusoid_maze
    timeout_s: 120              # as the maze in default.yaml
    modes: [ground, aerial]
    lidar: {range_noise_std_m: 0.03}
    odometry: {position_noise_std_m: 0.02, yaw_noise_std_deg: 0.5, velocity_noise_std_mps: 0.05,
               drift_mps: 0.02}
