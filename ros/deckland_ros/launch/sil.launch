<launch>
  <!-- Software in the loop: deckland's world (deckland_sim_node) publishes its sensors and
       /clock, deckland_node plans on them, and the world flies the plans. -->
  <arg name="config" default="$(find deckland_ros)/../../scenarios/paper/drift-moderate.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="bag" default=""/>
  <arg name="mute_on_state" default=""/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="deckland_ros" type="deckland_node" name="deckland_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="time_origin_s" value="1000"/>
    <param name="lockstep" value="true"/>
  </node>
  <node pkg="deckland_ros" type="deckland_sim_node" name="deckland_sim_node" output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="time_origin_s" value="1000"/>
    <param name="bag" value="$(arg bag)"/>
    <param name="mute_on_state" value="$(arg mute_on_state)"/>
  </node>
</launch>
