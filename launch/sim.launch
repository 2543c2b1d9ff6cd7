<!-- The whole stack on the simulated field (CI, the demo, development without the rover).
     hardware:=serial (default): fake_hardware emulates both Arduino controllers byte for byte
     behind pseudo-terminals and the very bridges of the rover talk to them.
     hardware:=topic: field_sim's topic adapter takes the commands and publishes the statuses
     itself (no serial link; also the only way to run faster than real time). -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="scenario" default="paper_field.yaml" doc="file in config/scenarios/"/>
  <arg name="realtime_factor" default="1.0" doc="sim seconds per wall second; 0 = as fast as possible (hardware:=topic only)"/>
  <arg name="camera" default="true" doc="render and publish the stereo pair"/>
  <arg name="localization" default="true" doc="run the localization node (dual EKF) on the simulated sensors"/>
  <arg name="datum" default="[31.472985, -83.531228, 110.0, 0.0]" doc="map frame datum for localization: the scenario's field origin (paper_field.yaml)"/>
  <arg name="hardware" default="serial" doc="serial: fake_hardware + bridges over ptys; topic: field_sim's topic adapter"/>
  <arg name="drive_port" default="$(optenv ROS_HOME /tmp)/fake_drive" doc="symlink to the fake drive controller's pty (hardware:=serial)"/>
  <arg name="manipulator_port" default="$(optenv ROS_HOME /tmp)/fake_manipulator" doc="symlink to the fake manipulator controller's pty (hardware:=serial)"/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="use_sim_time" value="true"/>
  </include>

  <group if="$(eval hardware == 'serial')">
    <!-- The field, the rover's physics and its sensors, /clock; the two controllers emulated
         (firmware logic) on the ptys.  Statuses come from the bridges. -->
    <node pkg="cotton_rover" type="fake_hardware" name="fake_hardware" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/fake_hardware.yaml"/>
      <param name="scenario" value="$(find cotton_rover)/config/scenarios/$(arg scenario)"/>
      <param name="realtime_factor" value="$(arg realtime_factor)"/>
      <param name="publish_camera" value="$(arg camera)"/>
      <param name="drive_port" value="$(arg drive_port)"/>
      <param name="manipulator_port" value="$(arg manipulator_port)"/>
    </node>
    <node pkg="cotton_rover" type="drive_bridge" name="drive_bridge" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/drive_bridge.yaml"/>
      <param name="port" value="$(arg drive_port)"/>
    </node>
    <node pkg="cotton_rover" type="manipulator_bridge" name="manipulator_bridge" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/manipulator_bridge.yaml"/>
      <param name="port" value="$(arg manipulator_port)"/>
    </node>
  </group>

  <!-- The field, the rover's physics and its sensors, /clock; takes the drive and manipulator
       commands itself (topic adapter, the simulator's controller models). -->
  <node if="$(eval hardware == 'topic')" pkg="cotton_rover" type="field_sim" name="field_sim"
        required="true">
    <rosparam command="load" file="$(find cotton_rover)/config/field_sim.yaml"/>
    <param name="scenario" value="$(find cotton_rover)/config/scenarios/$(arg scenario)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="publish_camera" value="$(arg camera)"/>
  </node>

  <include file="$(find cotton_rover)/launch/include/drive_odometry.launch"/>

  <include if="$(arg localization)" file="$(find cotton_rover)/launch/include/localization.launch">
    <arg name="datum" value="$(arg datum)"/>
  </include>
</launch>
