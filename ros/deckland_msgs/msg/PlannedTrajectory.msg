# The planner's full horizon with its derivatives (for trackers that feed forward velocity,
# acceleration and attitude, as deckland's SE(3) tracker does); TrajectoryReference carries
# the same positions and headings for the MRS control manager.
std_msgs/Header header
deckland_msgs/PlanSample[] samples
# The external acceleration on the UAV the plan assumes, in the world frame [m/s^2]
# (offset-free MPC): a tracker that feeds the samples' acceleration forward subtracts it.
geometry_msgs/Vector3 disturbance_accel
