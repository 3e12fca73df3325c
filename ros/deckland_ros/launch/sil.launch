<launch>
  <!-- Software in the loop: deckland's world (deckland_sim_node) publishes its sensors and
       /clock, deckland_node plans on them, and the world flies the plans. -->
  <arg name="config" default="$(find deckland_ros)/../../scenarios/paper/drift-moderate.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="bag" default=""/>
  <arg name="mute_on_state" default=""/>
  <arg name="rviz" default="false"/>
  <!-- true: the launch ends with the landing (the simulator is required and exits). -->
  <arg name="exit_after_run" default="false"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="deckland_ros" type="deckland_node" name="deckland_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="time_origin_s" value="1000"/>
    <param name="lockstep" value="true"/>
  </node>
  <node pkg="deckland_ros" type="deckland_sim_node" name="deckland_sim_node" output="screen"
        required="$(arg exit_after_run)">
    <param name="config" value="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="time_origin_s" value="1000"/>
    <param name="bag" value="$(arg bag)"/>
    <param name="mute_on_state" value="$(arg mute_on_state)"/>
    <param name="stay_after_run" value="$(eval not arg('exit_after_run'))"/>
  </node>
  <!-- rviz is not among scripts/deps' packages: apt install rviz. -->
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find deckland_ros)/rviz/deckland.rviz"/>
</launch>
