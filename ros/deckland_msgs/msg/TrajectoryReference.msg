# A trajectory reference, field for field as mrs_msgs/TrajectoryReference: `points` at `dt`
# from header.stamp, in header.frame_id. deckland_node publishes the planner's horizon
# (20 points at 0.1 s) with fly_now and use_heading set and loop false.
std_msgs/Header header
bool use_heading
bool fly_now
bool loop
float64 dt
deckland_msgs/Reference[] points
