# One sample of the MPC's plan (the state the tracker feeds forward): time, position,
# velocity and acceleration in the world frame (ENU), ZYX Euler angles [roll, pitch, yaw]
# and their rates, and the heading reference.
time stamp
geometry_msgs/Vector3 position
geometry_msgs/Vector3 velocity
geometry_msgs/Vector3 acceleration
geometry_msgs/Vector3 euler
geometry_msgs/Vector3 euler_rate
float64 heading
