<!-- The pre-flight check (config/preflight.yaml): every sensor's rate and frame, TF, GPS in RTK
     fixed, both serial links up with protocol v2, the path and the start, disk, clock; one table
     after `window` seconds, on preflight/report and preflight/ok (latched).  The harvest node
     with wait_for_preflight refuses ~start until preflight/ok is true.  The topics come from
     rover.launch's arguments (the same remapping as our consumers). -->
<launch>
  <arg name="window" default="5.0" doc="observation window before the table [s]"/>
  <arg name="imu1_topic" default="/imu_link1/data"/>
  <arg name="imu2_topic" default="/imu_link2/data"/>
  <arg name="left_image_topic" default="camera/left/image_raw"/>
  <arg name="right_image_topic" default="camera/right/image_raw"/>
  <arg name="left_info_topic" default="camera/left/camera_info"/>
  <arg name="right_info_topic" default="camera/right/camera_info"/>
  <arg name="camera_frames" default="ours" doc="ours (camera_*_optical_frame) | zed (the ZED driver's frames)"/>
  <arg name="harvest" default="true" doc="the navigation node runs: check its path and the start"/>
  <arg name="config" default="$(find cotton_rover)/config/preflight.yaml"/>

  <node pkg="cotton_rover" type="preflight" name="preflight" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="window" value="$(arg window)"/>
    <param name="imu1/topic" value="$(arg imu1_topic)"/>
    <param name="imu2/topic" value="$(arg imu2_topic)"/>
    <param name="left_image/topic" value="$(arg left_image_topic)"/>
    <param name="right_image/topic" value="$(arg right_image_topic)"/>
    <param name="left_info/topic" value="$(arg left_info_topic)"/>
    <param name="right_info/topic" value="$(arg right_info_topic)"/>
    <param if="$(eval camera_frames == 'zed')" name="left_image/frame_id" value="zed_left_camera_optical_frame"/>
    <param if="$(eval camera_frames == 'zed')" name="left_info/frame_id" value="zed_left_camera_optical_frame"/>
    <param if="$(eval camera_frames == 'zed')" name="right_image/frame_id" value="zed_right_camera_optical_frame"/>
    <param if="$(eval camera_frames == 'zed')" name="right_info/frame_id" value="zed_right_camera_optical_frame"/>
    <param unless="$(arg harvest)" name="navigation_ns" value="/no_navigation"/>
  </node>
</launch>
