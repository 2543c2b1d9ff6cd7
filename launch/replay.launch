<!-- Replay a recorded field bag on sim time: the model and the stack follow the bag's /clock.
     stack:=true plays only the sensor topics (IMUs, /wheel_odom, /gps/fix, the stereo pair and
     its camera_info) and runs the real localization and boll_detector nodes on them, so that the
     bag's own outputs (/odometry/*, /tf, /bolls/detections, ...) do not collide with theirs; for
     watching in rviz (rviz:=true).  For exact, repeatable figures use scripts/replay instead
     (docs/replay.md): the nodes' answers depend on the playback rate and on the machine. -->
<launch>
  <arg name="bag" doc="rosbag file to replay (absolute path; several: space-separated, in quotes)"/>
  <arg name="rate" default="1.0" doc="playback rate factor"/>
  <arg name="start" default="0.0" doc="seconds into the bag to start from"/>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="stack" default="false" doc="play only the sensor topics and run localization + perception on them"/>
  <arg name="images" default="throttled" doc="stack:=true: the bag's image topics, throttled (record's default) or raw"/>
  <arg name="localization_config" default="$(find cotton_rover)/config/localization.yaml" doc="stack:=true: localization parameter file"/>
  <arg name="detector_config" default="$(find cotton_rover)/config/boll_detector.yaml" doc="stack:=true: boll_detector parameter file"/>
  <arg name="perception" default="true" doc="stack:=true: also run the boll detector"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="use_sim_time" value="true"/>
  </include>

  <node unless="$(arg stack)" pkg="rosbag" type="play" name="player" required="true"
        args="--clock --rate=$(arg rate) --start=$(arg start) $(arg bag)"/>

  <group if="$(arg stack)">
    <!-- The recorded /wheel_odom stands in for wheel_odometry; the model's TF comes from
         robot_state_publisher (common.launch), so /tf and /tf_static are not played. -->
    <node pkg="rosbag" type="play" name="player" required="true"
          args="--clock --rate=$(arg rate) --start=$(arg start) $(arg bag) --topics
                /imu_link1/data /imu_link2/data /wheel_odom /gps/fix
                /camera/left/camera_info /camera/right/camera_info
                /camera/left/image_$(arg images) /camera/right/image_$(arg images)"/>
    <include file="$(find cotton_rover)/launch/include/localization.launch">
      <arg name="config" value="$(arg localization_config)"/>
    </include>
    <group if="$(arg perception)">
      <remap if="$(eval images != 'raw')" from="camera/left/image_raw" to="camera/left/image_$(arg images)"/>
      <remap if="$(eval images != 'raw')" from="camera/right/image_raw" to="camera/right/image_$(arg images)"/>
      <include file="$(find cotton_rover)/launch/include/perception.launch">
        <arg name="config" value="$(arg detector_config)"/>
      </include>
    </group>
  </group>
</launch>
