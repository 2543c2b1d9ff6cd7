<!-- The operator's view, on a laptop on the rover's network (docs/operator.md; docs/jetson.md
     sets the network up): export ROS_MASTER_URI=http://<the Jetson's address>:11311 and
     ROS_IP=<this laptop's address on that network> first, then
       roslaunch cotton_rover operator.launch
     rviz (config/rviz/operator.rviz) shows the robot, the taught path (navigation/path), the
     driven track, the detected bolls, the arm and the harvest state as text: the last four from
     operator_markers (operator/markers), run here so that the rover spends nothing on them.
     rviz starts when a display exists ($DISPLAY set); rviz:=false runs only operator_markers (e.g.
     rviz not installed), rviz:=true forces it. -->
<launch>
  <arg name="rviz" default="$(eval optenv('DISPLAY', '') != '')" doc="start rviz (needs the rviz package); default: when a display exists ($DISPLAY set)"/>
  <arg name="markers" default="true" doc="run operator_markers here (false: another laptop already does)"/>
  <arg name="pose_topic" default="/odometry/global" doc="nav_msgs/Odometry of the driven track"/>

  <node if="$(arg markers)" pkg="cotton_rover" type="operator_markers" name="$(anon operator_markers)">
    <rosparam command="load" file="$(find cotton_rover)/config/operator_markers.yaml"/>
    <param name="pose_topic" value="$(arg pose_topic)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="$(anon operator_rviz)"
        args="-d $(find cotton_rover)/config/rviz/operator.rviz"/>
</launch>
