<!-- Replay a recorded field bag on sim time: the model and the stack follow the bag's /clock. -->
<launch>
  <arg name="bag" doc="rosbag file to replay (absolute path)"/>
  <arg name="rate" default="1.0" doc="playback rate factor"/>
  <arg name="start" default="0.0" doc="seconds into the bag to start from"/>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="use_sim_time" value="true"/>
  </include>

  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock --rate=$(arg rate) --start=$(arg start) $(arg bag)"/>
</launch>
