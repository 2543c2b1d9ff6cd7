<!-- scripts/demo: the main job, headless, ending by itself with a printed summary.
     demo:=harvest (default): a simulated harvest of the paper's picking row (paper_picking.yaml)
       by the whole stack - fake Arduinos behind ptys, the serial bridges, wheel odometry, the
       dual EKF, the boll detector on the rendered stereo pair, the harvest state machine and the
       navigation node; demo_harvest prints the paper's picking table beside its navigation table.
     demo:=navigation: the whole stack on the simulated paper field - fake Arduinos
       (the firmware's own logic over ptys), the serial bridges, wheel odometry, the dual EKF and
       the navigation node steering on /odometry/global - follows the two rows and the headland
       turn; demo_navigation prints the paper's Table 2 of the true path error beside ours.
     demo:=drive: drive straight, hold an articulation on a circle, go silent; checks the
       turning radius against Lf cot(gamma/2) and the time to safe outputs.
     record:=true (default) records the run (docs/record.md) into $ROS_HOME/cotton_rover/runs,
     without images unless record_images:=throttled|full. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="demo" default="harvest" doc="harvest, navigation or drive"/>
  <arg name="hardware" default="serial" doc="sim.launch hardware: serial (bridges + fake Arduinos) or topic"/>
  <arg name="realtime_factor" default="2.0" doc="sim seconds per wall second (the harvest at 2.0 on 2 cores: the detector takes a whole core and falls behind the 10 Hz frames, a 737 s harvest against 640 s at 1.0 for the same picks in one run each, docs/harvest.md; 1.0 runs it at real time)"/>
  <arg name="scenario" default="$(eval 'paper_picking.yaml' if demo == 'harvest' else 'paper_field.yaml')" doc="file in config/scenarios/"/>
  <arg name="record" default="true" doc="record the run (sim.launch record, docs/record.md): a run directory in $ROS_HOME/cotton_rover/runs"/>
  <arg name="record_images" default="none" doc="images in the record: none (default: the demo's frames are rendered from the scenario; throttled costs ~0.65 GB/min and ~25% of a core) | throttled (stereo pairs at 2 Hz) | full"/>
  <arg name="notes" default="" doc="notes for the run's run.yaml"/>
  <!-- the demo's own configs, for run.yaml; the harvest demo's path comes from the field description -->
  <arg if="$(eval demo == 'harvest')" name="record_configs" value="$(find cotton_rover)/config/navigation.yaml $(find cotton_rover)/config/boll_detector.yaml $(find cotton_rover)/config/harvest.yaml $(find cotton_rover)/config/demo_harvest.yaml"/>
  <arg if="$(eval demo == 'navigation')" name="record_configs" value="$(find cotton_rover)/config/navigation.yaml $(find cotton_rover)/config/demo_navigation.yaml"/>
  <arg if="$(eval demo == 'drive')" name="record_configs" value="$(find cotton_rover)/config/demo_drive.yaml"/>
  <arg unless="$(eval demo in ('harvest', 'navigation', 'drive'))" name="record_configs" value=""/>

  <arg name="status_page" default="false" doc="serve the operator's status page on 127.0.0.1:8080 (docs/operator.md)"/>
  <include file="$(find cotton_rover)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="status_page" value="$(arg status_page)"/>
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="camera" value="$(eval demo == 'harvest')"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="localization" value="$(eval demo != 'drive')"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="record_images" value="$(arg record_images)"/>
    <arg name="notes" value="$(arg notes)"/>
    <arg name="launch_name" value="demo"/>
    <arg name="record_configs" value="$(arg record_configs)"/>
    <arg name="record_path_file" value="$(eval 'none' if demo == 'harvest' else '')"/>
  </include>

  <group if="$(eval demo == 'harvest')">
    <!-- navigation follows the picking row, generated from the field description -->
    <node pkg="cotton_rover" type="navigation" name="navigation" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/navigation.yaml"/>
      <param name="pose_topic" value="/odometry/global"/>
      <param name="path_source" value="field"/>
      <param name="field/row_count" value="1"/>
      <!-- the row with a 1.2 m lead-in: the rover starts 1 m before the row -->
    <param name="field/origin_x" value="-1.2"/>
    <param name="field/row_length" value="6.5"/>
    </node>
    <include file="$(find cotton_rover)/launch/include/perception.launch"/>
    <node pkg="cotton_rover" type="harvest" name="harvest" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/harvest.yaml"/>
      <param name="auto_start" value="true"/>
    </node>
    <node pkg="cotton_rover" type="demo_harvest" name="demo_harvest" required="true" output="screen">
      <rosparam command="load" file="$(find cotton_rover)/config/demo_harvest.yaml"/>
      <param name="scenario" value="$(find cotton_rover)/config/scenarios/$(arg scenario)"/>
    </node>
  </group>

  <group if="$(eval demo == 'navigation')">
    <node pkg="cotton_rover" type="navigation" name="navigation" required="true">
      <rosparam command="load" file="$(find cotton_rover)/config/navigation.yaml"/>
      <param name="pose_topic" value="/odometry/global"/>
    </node>
    <node pkg="cotton_rover" type="demo_navigation" name="demo_navigation" required="true"
          output="screen">
      <rosparam command="load" file="$(find cotton_rover)/config/demo_navigation.yaml"/>
    </node>
  </group>

  <node if="$(eval demo == 'drive')" pkg="cotton_rover" type="demo_drive" name="demo_drive"
        required="true" output="screen">
    <rosparam command="load" file="$(find cotton_rover)/config/demo_drive.yaml"/>
  </node>
</launch>
