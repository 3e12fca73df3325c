# One point of a trajectory reference, field for field as mrs_msgs/Reference: a position in
# the header's frame (ENU) [m] and a heading [rad].
geometry_msgs/Point position
float64 heading
