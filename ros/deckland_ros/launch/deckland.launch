<launch>
  <!-- deckland_node alone, for a real UAV on the MRS UAV System: its trajectory goes to the
       control manager, its inputs come from the UAV's estimator, the USV's link, the AprilTag
       detector, UVDAR and the range finder. Remap the inputs to your topics. -->
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="config" default="$(find deckland_ros)/../../scenarios/paper/drift-moderate.yaml"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="deckland_ros" type="deckland_node" name="deckland_node" output="screen">
      <param name="config" value="$(arg config)"/>
      <param name="frames/world" value="$(arg UAV_NAME)/gps_origin"/>
      <param name="frames/uav_body" value="$(arg UAV_NAME)/fcu"/>
      <param name="frames/camera" value="$(arg UAV_NAME)/bluefox_optflow_optical"/>
      <param name="frames/pad" value="$(arg UAV_NAME)/deckland_pad"/>
      <remap from="~trajectory" to="/$(arg UAV_NAME)/control_manager/trajectory_reference"/>
      <remap from="uav/odometry" to="/$(arg UAV_NAME)/odometry/odom_main"/>
      <remap from="uav/imu" to="/$(arg UAV_NAME)/mavros/imu/data_raw"/>
      <remap from="uav/range" to="/$(arg UAV_NAME)/garmin/range"/>
      <remap from="uav/apriltag/pose" to="/$(arg UAV_NAME)/apriltag/pad_pose"/>
      <remap from="uav/uvdar/pose" to="/$(arg UAV_NAME)/uvdar/usv_pose"/>
    </node>
  </group>
</launch>
