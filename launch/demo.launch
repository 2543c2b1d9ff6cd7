<!-- scripts/demo: the main job, headless, ending by itself with a printed summary.
     Today: drive the simulated rover, check the turning geometry and the drive watchdog. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <!-- serial: the fake Arduinos (the firmware's own logic over ptys) and the real bridges; when
       the demo stops commanding, the drive bridge commands the safe state after 0.2 s.
       topic: the simulator's controller models take the commands directly (watchdog 0.25 s). -->
  <arg name="hardware" default="serial" doc="sim.launch hardware: serial or topic"/>

  <include file="$(find cotton_rover)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="camera" value="false"/>
    <arg name="localization" value="false"/>
  </include>

  <node pkg="cotton_rover" type="demo_drive" name="demo_drive" required="true" output="screen">
    <rosparam command="load" file="$(find cotton_rover)/config/demo_drive.yaml"/>
  </node>
</launch>
