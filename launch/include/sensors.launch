<!-- The rover's sensors on the Jetson: gps_node reading gpsd (the RTK receiver, config/gps.yaml),
     and optionally the vendor drivers of the IMUs (imu_driver:=phidgets: two Phidget 1044 through
     phidgets_spatial + imu_filter_madgwick) and of the stereo camera (camera_driver:=zed: the ZED
     through zed_wrapper).  Any other IMU or stereo driver runs outside and is named by
     rover.launch's topic arguments (imu1_topic, ..., right_info_topic), which remap our
     consumers onto its topics.  check_drivers (scripts/check-drivers) says at start which driver
     package is missing and how to install it (docs/jetson.md).  Driver includes are only read
     when selected: a selected driver that is not installed stops roslaunch with "Resource not
     found: PACKAGE". -->
<launch>
  <arg name="gps" default="true" doc="run gps_node on gpsd"/>
  <arg name="gps_device" default="any" doc="receiver device gpsd reads (e.g. /dev/ttyUSB0); any = every gpsd device"/>
  <arg name="gps_baud" default="0" doc="ask gpsd to set the receiver to this baud rate (0 = gpsd's autobaud)"/>
  <arg name="gpsd_host" default="localhost" doc="gpsd host"/>
  <arg name="gpsd_port" default="2947" doc="gpsd TCP port"/>
  <arg name="imu_driver" default="none" doc="none (an external driver publishes imu1_topic/imu2_topic) | phidgets"/>
  <arg name="imu1_serial" default="-1" doc="phidgets: serial number of the front IMU (-1 = the first found)"/>
  <arg name="imu2_serial" default="-1" doc="phidgets: serial number of the rear IMU"/>
  <arg name="imu1_topic" default="/imu_link1/data" doc="sensor_msgs/Imu of the front IMU (with orientation)"/>
  <arg name="imu2_topic" default="/imu_link2/data" doc="sensor_msgs/Imu of the rear IMU"/>
  <arg name="camera_driver" default="none" doc="none (an external driver publishes the stereo topics) | zed"/>
  <arg name="zed_model" default="zed" doc="zed: camera model launch file of zed_wrapper (zed | zedm | zed2 | zed2i)"/>

  <node if="$(arg gps)" pkg="cotton_rover" type="gps_node" name="gps_node" respawn="true" respawn_delay="2"
        output="screen">
    <rosparam command="load" file="$(find cotton_rover)/config/gps.yaml"/>
    <param name="host" value="$(arg gpsd_host)"/>
    <param name="port" value="$(arg gpsd_port)"/>
    <param name="device" value="$(arg gps_device)"/>
    <param name="baud" value="$(arg gps_baud)"/>
  </node>

  <!-- Says which vendor driver packages exist and how to install the missing ones; exits. -->
  <node pkg="cotton_rover" type="check-drivers" name="check_drivers" output="screen"
        args="--imu-driver $(arg imu_driver) --camera-driver $(arg camera_driver)"/>

  <group if="$(eval imu_driver == 'phidgets')">
    <node pkg="nodelet" type="nodelet" name="imu1_manager" args="manager"/>
    <node pkg="nodelet" type="nodelet" name="imu1_driver" args="load phidgets_spatial/PhidgetsSpatialNodelet imu1_manager">
      <param name="serial" value="$(arg imu1_serial)"/>
      <param name="frame_id" value="imu1_link"/>
      <remap from="imu/data_raw" to="imu1/data_raw"/>
      <remap from="imu/mag" to="imu1/mag"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="imu1_filter" args="load imu_filter_madgwick/ImuFilterNodelet imu1_manager">
      <param name="use_mag" value="false"/>
      <param name="publish_tf" value="false"/>
      <remap from="imu/data_raw" to="imu1/data_raw"/>
      <remap from="imu/data" to="$(arg imu1_topic)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="imu2_manager" args="manager"/>
    <node pkg="nodelet" type="nodelet" name="imu2_driver" args="load phidgets_spatial/PhidgetsSpatialNodelet imu2_manager">
      <param name="serial" value="$(arg imu2_serial)"/>
      <param name="frame_id" value="imu2_link"/>
      <remap from="imu/data_raw" to="imu2/data_raw"/>
      <remap from="imu/mag" to="imu2/mag"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="imu2_filter" args="load imu_filter_madgwick/ImuFilterNodelet imu2_manager">
      <param name="use_mag" value="false"/>
      <param name="publish_tf" value="false"/>
      <remap from="imu/data_raw" to="imu2/data_raw"/>
      <remap from="imu/data" to="$(arg imu2_topic)"/>
    </node>
  </group>

  <group if="$(eval camera_driver == 'zed')">
    <!-- zed_wrapper's own URDF and TF are off: our URDF holds the camera; its optical frames are
         tied to the driver's by identity transforms. -->
    <group ns="zed">  <!-- /zed/zed_node/{left,right}/{image_rect_color,camera_info} -->
      <include file="$(find zed_wrapper)/launch/include/zed_camera.launch.xml">
        <arg name="camera_name" value="zed"/>
        <arg name="camera_model" value="$(arg zed_model)"/>
        <arg name="publish_urdf" value="false"/>
        <arg name="publish_tf" value="false"/>
      </include>
    </group>
    <node pkg="tf2_ros" type="static_transform_publisher" name="zed_left_frame"
          args="0 0 0 0 0 0 camera_left_optical_frame zed_left_camera_optical_frame"/>
    <node pkg="tf2_ros" type="static_transform_publisher" name="zed_right_frame"
          args="0 0 0 0 0 0 camera_right_optical_frame zed_right_camera_optical_frame"/>
  </group>
</launch>
