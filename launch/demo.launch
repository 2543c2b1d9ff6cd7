<!-- scripts/demo: the main job, headless, ending by itself with a printed summary.
     Today: drive the simulated rover, check the turning geometry and the drive watchdog. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>

  <include file="$(find cotton_rover)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="camera" value="false"/>
  </include>

  <node pkg="cotton_rover" type="demo_drive" name="demo_drive" required="true" output="screen">
    <rosparam command="load" file="$(find cotton_rover)/config/demo_drive.yaml"/>
  </node>
</launch>
