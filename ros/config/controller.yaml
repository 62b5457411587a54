# controller_node's vehicle model and gains (loaded into the node's private namespace by
# vehicle.launch). Every key is optional; the values shown are the defaults of
# burrow::vehicle::MultirotorParams, burrow::control::FlightControllerParams and
# RollingControllerParams (docs/vehicle.md "Flying controller", "Rolling controller"), SI units.
rate_hz: 200.0            # control cycles per second
max_state_age_s: 0.1      # older odometry: safe command
max_command_age_s: 0.5    # no position target for this long: hold position
vehicle:
  mass_kg: 2.5
  inertia_kgm2: [0.030, 0.030, 0.050]
  arm_length_m: 0.25
  thrust_rating: 0.63
  thrust_coefficient_n_per_rad2ps2: 1.0e-5
  torque_coefficient_nm_per_rad2ps2: 1.6e-7
flight:
  position_gain_per_s: [1.0, 1.0, 1.2]
  velocity_p_gain_per_s: [3.0, 3.0, 4.0]
  max_speed_xy_mps: 2.0
  max_speed_z_mps: 1.0
  max_tilt_rad: 0.6
rolling:
  max_speed_mps: 1.5
  max_pitch_rad: 0.5
  thrust_fraction_of_weight: 0.5
