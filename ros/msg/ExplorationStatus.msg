# One decision of mission_node (burrow::exploration::Explorer, issue 19; thesis §3.4.1), per cycle
# on ~status.

std_msgs/Header header            # stamp of the cycle; frame_id: the odometry frame
string behaviour                  # start, transition_to_frontier, push_frontier, return_to_base,
                                  # land, finished (MissionState)
string outcome                    # running, returned, landed_away, ... (MissionOutcome)
string return_reason              # none, energy, commanded, explored, stuck
string replan_status              # ok, no_frontier, no_reachable_frontier, ... (last replan)
bool has_goal                     # `goal` is meaningful
geometry_msgs/Point goal          # the mission goal [m], odometry frame
string goal_mode                  # ground / aerial
uint32 clusters                   # frontier clusters of the last replan
uint32 frontier_cells             # frontier cells in the index
float64 energy_left_j             # battery [J]
float64 energy_home_j             # energy of the way home [J] (inf: unknown)
float64 known_volume_m3           # explored volume [m^3]
bool map_trusted                  # false after a localisation loss
string last_transition            # "<from> -> <to>: <reason>" of the last transition
