# Status of controller_node, published on ~status when it changes and at ~status_rate_hz.

std_msgs/Header header              # stamp of the cycle; frame_id: the odometry frame
string mobility_mode                # ground (rolling controller) / aerial (flight controller)
string status                       # ok, no_state, stale_state, bad_state, no_command,
                                    # stale_command, bad_command, or the controller's own status
                                    # (non_finite_target, unsupported_frame, ...)
string reason                       # a sentence for the operator (empty when ok)
bool safe_command                   # the motors hold a safe command instead of tracking
float64 state_age_s                 # age of the state used [s] (-1: none yet)
float64 command_age_s               # age of the position target [s] (-1: none yet)
geometry_msgs/Vector3 velocity_setpoint   # odometry frame [m/s] (rolling: forward speed in x)
float64 collective_thrust_n         # desired collective thrust [N]
bool saturated                      # tilt, thrust or pitch limit active
uint64 cycles                       # control cycles since start
uint64 safe_cycles                  # of them with a safe command
