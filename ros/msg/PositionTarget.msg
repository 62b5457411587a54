# The Position Target of the local planner (thesis §6.2.6): burrow::PositionTarget.
# Which fields matter follows from the control modes: position control uses position / yaw,
# velocity control uses velocity / yaw_rate.
# header.frame_id: the frame of x and y (the odometry frame, or the gravity-aligned body frame).

uint8 MOBILITY_GROUND=0
uint8 MOBILITY_AERIAL=1

uint8 CONTROL_POSITION=0
uint8 CONTROL_VELOCITY=1

uint8 FRAME_ODOMETRY=0
uint8 FRAME_GRAVITY_ALIGNED_BODY=1

# Reference of position.z / velocity.z.
uint8 Z_ODOMETRY=0
uint8 Z_BODY=1
uint8 Z_GROUND=2
uint8 Z_CEILING=3

std_msgs/Header header
uint8 mobility_mode
uint8 xy_control
uint8 z_control
uint8 xy_frame
uint8 z_frame
geometry_msgs/Point position     # [m]
geometry_msgs/Vector3 velocity   # [m/s]
float64 yaw                      # [rad] in the xy frame
float64 yaw_rate                 # [rad/s]
