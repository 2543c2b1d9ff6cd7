<!-- The whole stack on the simulated field (CI, the demo, development without the rover).
     hardware:=serial (default): fake_hardware emulates both Arduino controllers byte for byte
     behind pseudo-terminals and the very bridges of the rover talk to them.
     hardware:=topic: field_sim's topic adapter takes the commands and publishes the statuses
     itself (no serial link; also the only way to run faster than real time).
     record:=true records the run as on the rover (launch/include/record.launch, docs/record.md),
     with the scenario and the simulator's truth topics; default false (CI, the rostests).
     status_page:=true serves the operator's status page as on the rover (docs/operator.md),
     on status_page_bind (default 127.0.0.1) and status_page_port. -->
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
  <arg name="status_page" default="false" doc="serve the operator's status page (docs/operator.md)"/>
  <arg name="status_page_bind" default="127.0.0.1" doc="IPv4 address of the status page"/>
  <arg name="status_page_port" default="" doc="its TCP port; empty = config/status_page.yaml's (8080)"/>
  <arg name="status_page_token_file" default="" doc="file with the page's command token; empty = config/status_page.yaml's, none = read-only"/>
  <arg name="respawn" default="false" doc="respawn the bridges and wheel_odometry 1 s after they die (as rover.launch the bridges: longer than the harvest's input_timeout, so a restart shows as a stale input) instead of ending the launch (the fault rostest); fake_hardware and localization stay required"/>
  <arg name="record" default="false" doc="record the run (rosbag splits and run.yaml, docs/record.md)"/>
  <arg name="record_images" default="throttled" doc="images in the record: throttled (stereo pairs at 2 Hz) | full | none"/>
  <arg name="notes" default="" doc="notes for the run's run.yaml"/>
  <arg name="runs_dir" default="" doc="directory of the run directories; empty = $ROS_HOME/cotton_rover/runs"/>
  <arg name="launch_name" default="sim" doc="run.yaml launch: sim, or the including launch (demo)"/>
  <arg name="record_configs" default="" doc="more config files for run.yaml, from the including launch (space-separated)"/>
  <arg name="record_path_file" default="" doc="taught path for run.yaml: empty = navigation.yaml's among the configs, none = no path file"/>
  <!-- the configs this launch loads, for run.yaml -->
  <arg if="$(eval hardware == 'serial')" name="record_hardware_configs" value="$(find cotton_rover)/config/fake_hardware.yaml $(find cotton_rover)/config/drive_bridge.yaml $(find cotton_rover)/config/manipulator_bridge.yaml"/>
  <arg unless="$(eval hardware == 'serial')" name="record_hardware_configs" value="$(find cotton_rover)/config/field_sim.yaml"/>
  <arg if="$(arg localization)" name="record_localization_config" value="$(find cotton_rover)/config/localization.yaml"/>
  <arg unless="$(arg localization)" name="record_localization_config" value=""/>

  <include file="$(find cotton_rover)/launch/include/common.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="use_sim_time" value="true"/>
  </include>

  <include if="$(arg status_page)" file="$(find cotton_rover)/launch/include/status_page.launch">
    <arg name="bind" value="$(arg status_page_bind)"/>
    <arg name="port" value="$(arg status_page_port)"/>
    <arg name="token_file" value="$(arg status_page_token_file)"/>
  </include>

  <include file="$(find cotton_rover)/launch/include/record.launch">
    <arg name="record" value="$(arg record)"/>
    <arg name="images" value="$(arg record_images)"/>
    <arg name="notes" value="$(arg notes)"/>
    <arg name="runs_dir" value="$(arg runs_dir)"/>
    <arg name="launch_name" value="$(arg launch_name)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="datum" value="$(arg datum)"/>
    <arg name="path_file" value="$(arg record_path_file)"/>
    <arg name="configs" value="$(find cotton_rover)/config/scenarios/$(arg scenario) $(arg record_hardware_configs) $(find cotton_rover)/config/wheel_odometry.yaml $(arg record_localization_config) $(arg record_configs)"/>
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
    <node pkg="cotton_rover" type="drive_bridge" name="drive_bridge"
          required="$(eval not respawn)" respawn="$(arg respawn)" respawn_delay="1">
      <rosparam command="load" file="$(find cotton_rover)/config/drive_bridge.yaml"/>
      <param name="port" value="$(arg drive_port)"/>
    </node>
    <node pkg="cotton_rover" type="manipulator_bridge" name="manipulator_bridge"
          required="$(eval not respawn)" respawn="$(arg respawn)" respawn_delay="1">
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

  <include file="$(find cotton_rover)/launch/include/drive_odometry.launch">
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <include if="$(arg localization)" file="$(find cotton_rover)/launch/include/localization.launch">
    <arg name="datum" value="$(arg datum)"/>
  </include>
</launch>
