<!-- The whole stack on the simulated field (CI, the demo, development without the rover). -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="scenario" default="paper_field.yaml" doc="file in config/scenarios/"/>
  <arg name="realtime_factor" default="1.0" doc="sim seconds per wall second; 0 = as fast as possible"/>
  <arg name="camera" default="true" doc="render and publish the stereo pair"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="use_sim_time" value="true"/>
  </include>

  <!-- The field, the rover's physics and its sensors; /clock.  Until the serial emulation
       exists it also takes the drive and manipulator commands itself (topic adapter). -->
  <node pkg="cotton_rover" type="field_sim" name="field_sim" required="true">
    <rosparam command="load" file="$(find cotton_rover)/config/field_sim.yaml"/>
    <param name="scenario" value="$(find cotton_rover)/config/scenarios/$(arg scenario)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="publish_camera" value="$(arg camera)"/>
  </node>

  <include file="$(find cotton_rover)/launch/include/drive_odometry.launch"/>
</launch>
