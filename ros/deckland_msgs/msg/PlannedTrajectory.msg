# The planner's full horizon with its derivatives (for trackers that feed forward velocity,
# acceleration and attitude, as deckland's SE(3) tracker does); TrajectoryReference carries
# the same positions and headings for the MRS control manager.
std_msgs/Header header
deckland_msgs/PlanSample[] samples
