# Status of one local planner cycle (thesis §6.2.6 "Local Planner Status"), one per cloud.
uint8 WAITING=0
uint8 RUNNING=1
uint8 STUCK=2

std_msgs/Header header     # stamp of the cloud; frame_id: the planning frame
uint8 status
string reason              # why Waiting / Stuck (empty when Running)
string planner             # planner kind
string cloud_status        # empty, noisy, usable (or "rejected" when the message was malformed)
int32 selected             # index of the chosen primitive, -1 for none
uint32 primitives
uint32 free
uint32 near_collision
uint32 collision
uint32 infeasible
uint32 cloud_points_in     # points of the raw cloud
uint32 cloud_points_out    # points after processing
float64 planning_time_s    # wall time of the cycle (processing + KD-tree + planning) [s]
