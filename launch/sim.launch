<!-- The whole stack on fake hardware (CI, the demo, development without the rover). -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <!-- Stand-in for the drive controller and the rover (topic level). -->
  <node pkg="cotton_rover" type="fake_hardware" name="fake_hardware" required="true">
    <rosparam command="load" file="$(find cotton_rover)/config/fake_hardware.yaml"/>
  </node>
</launch>
