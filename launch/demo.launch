<!-- scripts/demo: the main job, headless, ending by itself with a printed summary.
     demo:=navigation (default): the whole stack on the simulated paper field - fake Arduinos
       (the firmware's own logic over ptys), the serial bridges, wheel odometry, the dual EKF and
       the navigation node steering on /odometry/global - follows the two rows and the headland
       turn; demo_navigation prints the paper's Table 2 of the true path error beside ours.
     demo:=drive: drive straight, hold an articulation on a circle, go silent; checks the
       turning radius against Lf cot(gamma/2) and the time to safe outputs. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="demo" default="navigation" doc="navigation or drive"/>
  <arg name="hardware" default="serial" doc="sim.launch hardware: serial (bridges + fake Arduinos) or topic"/>
  <arg name="realtime_factor" default="2.0" doc="sim seconds per wall second"/>

  <include file="$(find cotton_rover)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="camera" value="false"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="localization" value="$(eval demo == 'navigation')"/>
  </include>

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
