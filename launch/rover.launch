<!-- The real rover on the Jetson: the robot model, the serial bridges to the two Arduino Mega
     controllers (drive_bridge, manipulator_bridge), the wheel odometry and the dual EKF; with
     harvest:=true (default) also the navigation node on /odometry/global (config/navigation.yaml:
     the taught path file), boll_detector on the ZED topics (camera/{left,right}/...) and the
     harvest node, which waits for `rosservice call /harvest/start`.
     boll_detector runs the field model (detector_config, default config/boll_detector_field.yaml);
     detector_config:=$(find cotton_rover)/config/boll_detector.yaml runs the shipped fast model,
     model:=PREFIX any darknet model.  backend:=cuda runs it on the Jetson's GPU (an OpenCV built
     with CUDA; target cuda unless target:=cuda_fp16 is given).
     record:=true (default) records the run (launch/include/record.launch, docs/record.md) into
     runs_dir (default ~/.ros/cotton_rover/runs/<UTC date time>/): the topic set with stereo
     pairs at 0.5 Hz, record_image_rate (record_images:=full every frame, none no image) and run.yaml with notes:="...",
     the git revision, the configs below and the taught path.
     Sensors (launch/include/sensors.launch, docs/jetson.md): gps_node on gpsd (gps_device,
     gps_baud); the IMUs and the stereo pair from any driver, named by imu1_topic ... right_info_topic
     (our consumers are remapped onto them), or started here with imu_driver:=phidgets /
     camera_driver:=zed.  preflight (launch/include/preflight.launch) checks the rover first and
     the harvest refuses ~start until it passes; preflight:=false skips it for bench tests.
     The operator's status page (launch/include/status_page.launch, docs/operator.md) serves state,
     counts, speed, faults and the GPS fix on status_page_bind (the rover's Wi-Fi address for a
     phone; default config/status_page.yaml's 127.0.0.1), with pause / resume / stop for the holder
     of the token in ~/.ros/cotton_rover/status_page_token; status_page:=false leaves it out. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="drive_port" default="/dev/ttyACM0" doc="serial port of the drive controller"/>
  <arg name="manipulator_port" default="/dev/ttyACM1" doc="serial port of the manipulator controller"/>
  <arg name="baud" default="115200" doc="serial baud rate of both controllers"/>
  <arg name="harvest" default="true" doc="run navigation, boll_detector and the harvest node"/>
  <arg name="detector_config" default="$(find cotton_rover)/config/boll_detector_field.yaml" doc="boll_detector parameter file: the field model (default) or config/boll_detector.yaml (the shipped fast model)"/>
  <arg name="model" default="" doc="darknet model prefix for boll_detector (PREFIX.cfg/.weights/.names); empty = the detector_config's"/>
  <arg name="dnn_backend" default="" doc="older name of backend"/>
  <arg name="dnn_target" default="" doc="older name of target"/>
  <arg name="backend" default="$(arg dnn_backend)" doc="OpenCV DNN backend for boll_detector (default | opencv | cuda: a Jetson OpenCV with CUDA); empty = the detector_config's"/>
  <arg name="target" default="$(arg dnn_target)" doc="OpenCV DNN target for boll_detector (cpu | cuda | cuda_fp16); empty = cuda with backend:=cuda, else the detector_config's"/>
  <arg name="record" default="true" doc="record the run (rosbag splits and run.yaml, docs/record.md)"/>
  <arg name="record_images" default="throttled" doc="images in the record: throttled (stereo pairs at record_image_rate) | full | none"/>
  <arg name="datum" default="" doc="'[lat, lon, alt, heading]' of the map frame (e.g. a corner of the field): set it so that a path taught on one day lines up on another; empty = the map frame starts at the first good fix of each launch"/>
  <arg name="record_image_rate" default="0.5" doc="stereo pairs per second with record_images:=throttled [Hz] (0.5 Hz: ~10 GB per hour; 2 Hz: ~40 GB)"/>
  <arg name="notes" default="" doc="operator's notes for the run's run.yaml (field, weather, rows, ...)"/>
  <arg name="runs_dir" default="" doc="directory of the run directories; empty = ~/.ros/cotton_rover/runs ($ROS_HOME/cotton_rover/runs)"/>
  <!-- the configs this launch loads, for run.yaml (navigation.yaml names the taught path) -->
  <arg if="$(arg harvest)" name="record_harvest_configs" value="$(find cotton_rover)/config/navigation.yaml $(arg detector_config) $(find cotton_rover)/config/harvest.yaml"/>
  <arg unless="$(arg harvest)" name="record_harvest_configs" value=""/>

  <arg name="status_page" default="true" doc="serve the operator's status page (docs/operator.md)"/>
  <arg name="status_page_bind" default="" doc="IPv4 address of the status page: the rover's Wi-Fi address for a phone; empty = config/status_page.yaml's (127.0.0.1)"/>
  <arg name="status_page_token_file" default="" doc="file with the page's command token; empty = config/status_page.yaml's (~/.ros/cotton_rover/status_page_token), none = read-only"/>
  <arg name="preflight" default="true" doc="run the pre-flight check; the harvest waits for it (false: bench tests)"/>
  <arg name="preflight_window" default="5.0" doc="pre-flight observation window [s]"/>
  <arg name="gps" default="true" doc="run gps_node on gpsd"/>
  <arg name="gps_device" default="any" doc="GPS receiver device gpsd reads (e.g. /dev/ttyUSB0); any = every gpsd device"/>
  <arg name="gps_baud" default="0" doc="ask gpsd to set the receiver to this baud rate (0 = gpsd's autobaud)"/>
  <arg name="imu_driver" default="none" doc="none (an external driver publishes imu1_topic, imu2_topic) | phidgets (two Phidget 1044)"/>
  <arg name="imu1_serial" default="-1" doc="phidgets: serial number of the front IMU"/>
  <arg name="imu2_serial" default="-1" doc="phidgets: serial number of the rear IMU"/>
  <arg name="camera_driver" default="none" doc="none (an external stereo driver) | zed (zed_wrapper)"/>
  <arg name="zed_model" default="zed" doc="zed: zed | zedm | zed2 | zed2i"/>
  <arg name="imu1_topic" default="/imu_link1/data" doc="sensor_msgs/Imu of the front IMU"/>
  <arg name="imu2_topic" default="/imu_link2/data" doc="sensor_msgs/Imu of the rear IMU"/>
  <arg name="left_image_topic" default="$(eval '/zed/zed_node/left/image_rect_color' if camera_driver == 'zed' else 'camera/left/image_raw')" doc="rectified left image"/>
  <arg name="right_image_topic" default="$(eval '/zed/zed_node/right/image_rect_color' if camera_driver == 'zed' else 'camera/right/image_raw')" doc="rectified right image"/>
  <arg name="left_info_topic" default="$(eval '/zed/zed_node/left/camera_info' if camera_driver == 'zed' else 'camera/left/camera_info')" doc="left camera_info"/>
  <arg name="right_info_topic" default="$(eval '/zed/zed_node/right/camera_info' if camera_driver == 'zed' else 'camera/right/camera_info')" doc="right camera_info"/>

  <!-- Every consumer below reads the sensors under our names; these point them at the drivers'. -->
  <remap from="/imu_link1/data" to="$(arg imu1_topic)"/>
  <remap from="/imu_link2/data" to="$(arg imu2_topic)"/>
  <remap from="camera/left/image_raw" to="$(arg left_image_topic)"/>
  <remap from="camera/right/image_raw" to="$(arg right_image_topic)"/>
  <remap from="camera/left/camera_info" to="$(arg left_info_topic)"/>
  <remap from="camera/right/camera_info" to="$(arg right_info_topic)"/>

  <include if="$(arg preflight)" file="$(find cotton_rover)/launch/include/preflight.launch">
    <arg name="window" value="$(arg preflight_window)"/>
    <arg name="harvest" value="$(arg harvest)"/>
    <arg name="camera_frames" value="$(eval 'zed' if camera_driver == 'zed' else 'ours')"/>
    <arg name="imu1_topic" value="$(arg imu1_topic)"/>
    <arg name="imu2_topic" value="$(arg imu2_topic)"/>
    <arg name="left_image_topic" value="$(arg left_image_topic)"/>
    <arg name="right_image_topic" value="$(arg right_image_topic)"/>
    <arg name="left_info_topic" value="$(arg left_info_topic)"/>
    <arg name="right_info_topic" value="$(arg right_info_topic)"/>
  </include>
  <include file="$(find cotton_rover)/launch/include/sensors.launch">
    <arg name="gps" value="$(arg gps)"/>
    <arg name="gps_device" value="$(arg gps_device)"/>
    <arg name="gps_baud" value="$(arg gps_baud)"/>
    <arg name="imu_driver" value="$(arg imu_driver)"/>
    <arg name="imu1_serial" value="$(arg imu1_serial)"/>
    <arg name="imu2_serial" value="$(arg imu2_serial)"/>
    <arg name="imu1_topic" value="$(arg imu1_topic)"/>
    <arg name="imu2_topic" value="$(arg imu2_topic)"/>
    <arg name="camera_driver" value="$(arg camera_driver)"/>
    <arg name="zed_model" value="$(arg zed_model)"/>
  </include>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <include if="$(arg status_page)" file="$(find cotton_rover)/launch/include/status_page.launch">
    <arg name="bind" value="$(arg status_page_bind)"/>
    <arg name="token_file" value="$(arg status_page_token_file)"/>
  </include>

  <include file="$(find cotton_rover)/launch/include/record.launch">
    <arg name="record" value="$(arg record)"/>
    <arg name="images" value="$(arg record_images)"/>
    <arg name="image_rate" value="$(arg record_image_rate)"/>
    <arg name="datum" value="$(arg datum)"/>
    <arg name="notes" value="$(arg notes)"/>
    <arg name="runs_dir" value="$(arg runs_dir)"/>
    <arg name="launch_name" value="rover"/>
    <arg name="configs" value="$(find cotton_rover)/config/drive_bridge.yaml $(find cotton_rover)/config/manipulator_bridge.yaml $(find cotton_rover)/config/wheel_odometry.yaml $(find cotton_rover)/config/localization.yaml $(arg record_harvest_configs)"/>
  </include>

  <!-- A bridge that dies is restarted; the controllers' 250 ms watchdogs hold the rover safe
       meanwhile, and the restarted bridge refuses motion until a fresh command arrives. -->
  <node pkg="cotton_rover" type="drive_bridge" name="drive_bridge" respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(find cotton_rover)/config/drive_bridge.yaml"/>
    <param name="port" value="$(arg drive_port)"/>
    <param name="baud" value="$(arg baud)"/>
  </node>
  <node pkg="cotton_rover" type="manipulator_bridge" name="manipulator_bridge" respawn="true"
        respawn_delay="1">
    <rosparam command="load" file="$(find cotton_rover)/config/manipulator_bridge.yaml"/>
    <param name="port" value="$(arg manipulator_port)"/>
    <param name="baud" value="$(arg baud)"/>
  </node>

  <include file="$(find cotton_rover)/launch/include/drive_odometry.launch"/>
  <!-- map frame from the first good RTK fix -->
  <include file="$(find cotton_rover)/launch/include/localization.launch">
    <arg name="datum" value="$(arg datum)"/>
  </include>

  <group if="$(arg harvest)">
    <node pkg="cotton_rover" type="navigation" name="navigation" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/navigation.yaml"/>
      <param name="pose_topic" value="/odometry/global"/>
    </node>
    <include file="$(find cotton_rover)/launch/include/perception.launch">
      <arg name="config" value="$(arg detector_config)"/>
      <arg name="model" value="$(arg model)"/>
      <arg name="backend" value="$(arg backend)"/>
      <arg name="target" value="$(arg target)"/>
    </include>
    <node pkg="cotton_rover" type="harvest" name="harvest" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/harvest.yaml"/>
      <param name="wait_for_preflight" value="$(arg preflight)"/>
    </node>
  </group>
</launch>
