<!-- The run record (docs/record.md): scripts/record_run makes a run directory
     <runs_dir>/<UTC date time>/ with run.yaml (git revision, the configs used and their sha256,
     the taught path, the notes) and records the topic set of config/record.yaml with one
     `rosbag record` - lz4-compressed, split by size (run_0.bag, run_1.bag, ...; a crash loses at
     most the open split run_N.bag.active, which `rosbag reindex` mostly recovers).
     images:=throttled (default) records the stereo pairs at image_rate through
     scripts/image_throttle, images:=full every frame, images:=none no image.
     The recorder is not required: a recorder that dies never stops the rover; it is restarted
     into a new run directory.  Included by rover.launch (record:=true) and sim.launch. -->
<launch>
  <arg name="record" default="true" doc="record the run"/>
  <arg name="runs_dir" default="" doc="directory of the run directories; empty = $ROS_HOME/cotton_rover/runs (~/.ros/cotton_rover/runs without ROS_HOME)"/>
  <arg name="images" default="throttled" doc="throttled: stereo pairs at image_rate | full: every frame (about 55 MB/s before lz4) | none"/>
  <arg name="image_rate" default="2.0" doc="stereo pairs per second recorded with images:=throttled [Hz]"/>
  <arg name="split_size" default="1024" doc="bag split size [MB]: a crash loses at most the open split"/>
  <arg name="notes" default="" doc="operator's free text for run.yaml (field, weather, row numbers, ...)"/>
  <arg name="launch_name" default="" doc="the launch that records: rover | sim | demo | lockstep (run.yaml launch)"/>
  <arg name="scenario" default="" doc="simulator scenario file (sim only); non-empty also records the simulator's truth topics"/>
  <arg name="datum" default="" doc="the localization's map datum '[lat, lon, alt, heading]' for run.yaml; empty = the map frame starts at the first good fix"/>
  <arg name="path_file" default="" doc="taught path file copied to the run; empty = navigation.yaml's path_file among configs, none = no path"/>
  <arg name="configs" default="" doc="space-separated config files used by the launch, copied into the run with their sha256"/>
  <arg name="config" default="$(find cotton_rover)/config/record.yaml" doc="the topic lists and rosbag settings"/>

  <group if="$(arg record)">
    <node pkg="cotton_rover" type="record_run" name="record" output="screen" respawn="true"
          respawn_delay="2">
      <param name="runs_dir" type="str" value="$(arg runs_dir)"/>
      <param name="images" type="str" value="$(arg images)"/>
      <param name="image_rate" type="double" value="$(arg image_rate)"/>
      <param name="split_size" type="int" value="$(arg split_size)"/>
      <param name="notes" type="str" value="$(arg notes)"/>
      <param name="launch_name" type="str" value="$(arg launch_name)"/>
      <param name="scenario" type="str" value="$(arg scenario)"/>
      <param name="path_file" type="str" value="$(arg path_file)"/>
      <param name="datum" type="str" value="$(arg datum)"/>
      <param name="configs" type="str" value="$(arg configs)"/>
      <param name="config" type="str" value="$(arg config)"/>
    </node>
    <node if="$(eval images == 'throttled')" pkg="cotton_rover" type="image_throttle"
          name="image_throttle" respawn="true" respawn_delay="2">
      <param name="rate" type="double" value="$(arg image_rate)"/>
    </node>
  </group>
</launch>
