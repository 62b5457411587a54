# Decision of one mid-level planner cycle (burrow::scenario::HybridMission, thesis §3.3, §7.4):
# published by mid_level_planner_node on ~status, and recorded per cycle by `burrow sim --record`
# for hybrid runs (/mid_level_planner/status), where `burrow replay` reads use_planner.

std_msgs/Header header      # stamp of the cycle; frame_id: the odometry frame
bool use_planner            # true: the local planner plans towards `goal` in `mobility_mode`;
                            # false: the direct position target goes to the controller
string service_mode         # mobility service after the cycle: idle, hover, take_off, land, ...
string mobility_mode        # ground / aerial
geometry_msgs/Point goal    # the local planner's goal [m] in goal_frame (meaningful if use_planner)
string goal_frame           # tf frame of goal: the odometry or the gravity-aligned body frame
bool stuck                  # the mission cannot go on (no path, take-off vetoed)
string stuck_reason         # why (empty unless stuck)
