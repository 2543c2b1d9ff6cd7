<!-- The real rover on the Jetson.  The serial bridges to the two Arduino Mega controllers
     (drive_bridge, manipulator_bridge) join here with the hardware-interface issue; their
     ports are declared now so that deployment scripts do not change. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="drive_port" default="/dev/ttyACM0" doc="serial port of the drive controller"/>
  <arg name="manipulator_port" default="/dev/ttyACM1" doc="serial port of the manipulator controller"/>
  <arg name="baud" default="115200" doc="serial baud rate of both controllers"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <include file="$(find cotton_rover)/launch/include/drive_odometry.launch"/>

  <group ns="hardware">
    <param name="drive_port" value="$(arg drive_port)"/>
    <param name="manipulator_port" value="$(arg manipulator_port)"/>
    <param name="baud" value="$(arg baud)"/>
  </group>
</launch>
