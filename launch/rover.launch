<!-- The real rover on the Jetson: the robot model, the serial bridges to the two Arduino Mega
     controllers (drive_bridge, manipulator_bridge) and the wheel odometry. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="drive_port" default="/dev/ttyACM0" doc="serial port of the drive controller"/>
  <arg name="manipulator_port" default="/dev/ttyACM1" doc="serial port of the manipulator controller"/>
  <arg name="baud" default="115200" doc="serial baud rate of both controllers"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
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
  <include file="$(find cotton_rover)/launch/include/localization.launch"/>
</launch>
