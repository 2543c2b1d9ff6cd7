<!-- drive/status (encoder ticks, articulation) -> /wheel_odom, on the rover and in simulation. -->
<launch>
  <node pkg="cotton_rover" type="wheel_odometry" name="wheel_odometry">
    <rosparam command="load" file="$(find cotton_rover)/config/wheel_odometry.yaml"/>
  </node>
</launch>
