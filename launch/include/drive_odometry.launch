<!-- drive/status (encoder ticks, articulation) -> /wheel_odom, on the rover and in simulation. -->
<launch>
  <arg name="respawn" default="false" doc="respawn the node 1 s after it dies (the fault rostest)"/>
  <node pkg="cotton_rover" type="wheel_odometry" name="wheel_odometry" respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(find cotton_rover)/config/wheel_odometry.yaml"/>
  </node>
</launch>
