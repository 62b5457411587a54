# Motor commands of controller_node (burrow::control's flight or rolling controller, thesis
# §3.5.1), one per control cycle. Rotors in the order of burrow::vehicle::RotorVector:
# 0 front-left, 1 rear-left, 2 rear-right, 3 front-right (X layout, docs/vehicle.md).

uint8 MOBILITY_GROUND=0
uint8 MOBILITY_AERIAL=1

std_msgs/Header header          # stamp of the cycle; frame_id: the body frame
uint8 mobility_mode             # the controller that ran: rolling (GROUND) or flying (AERIAL)
float64[4] rotor_speed_radps    # commanded rotor speeds [rad/s], in [0, max_rotor_speed_radps]
float64[4] throttle             # rotor_speed_radps / max_rotor_speed_radps, in [0, 1]
float64 max_rotor_speed_radps   # sqrt(T_max / k_f) of the vehicle [rad/s]
bool safe_command               # true: a safe command (no or stale state or command), not tracking
