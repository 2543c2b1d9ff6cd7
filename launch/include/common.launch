<!-- Shared by rover.launch, sim.launch and replay.launch: the robot model, its TF, and rviz
     when a display exists. -->
<launch>
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="use_sim_time" default="false" doc="follow /clock (simulation, bag replay)"/>

  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <param name="robot_description" textfile="$(find cotton_rover)/urdf/cotton_rover.urdf"/>

  <!-- base_link -> every sensor, the rear half and the manipulator, from /joint_states -->
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="20.0"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find cotton_rover)/config/rviz/cotton_rover.rviz"/>
</launch>
