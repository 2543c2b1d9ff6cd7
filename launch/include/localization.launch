<!-- The localization node (dual EKF + navsat transform + parameter filter) with the paper's
     sensor setup.  Subscribes /imu_link1/data, /imu_link2/data, /wheel_odom, /gps/fix; publishes
     /odometry/local, /odometry/global, /odometry/gps, /gps/filtered,
     localization/model_parameters, TF odom->base_link and map->odom, /diagnostics.
     datum:="[lat, lon, alt, heading]" makes the map frame that datum's ENU frame turned by
     heading (e.g. the simulator's field origin, so that /odometry/global compares with
     ground_truth/odom); by default the map frame comes from the first good fix. -->
<launch>
  <arg name="config" default="$(find cotton_rover)/config/localization.yaml" doc="parameter file (LocalizationParams)"/>
  <arg name="datum" default="" doc="'[lat, lon, alt, heading]' of the map frame; empty = from the first good fix"/>
  <node pkg="cotton_rover" type="localization" name="localization" required="true" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param if="$(eval datum != '')" name="navsat/use_datum" value="true"/>
    <rosparam if="$(eval datum != '')" param="navsat/datum" subst_value="true">$(arg datum)</rosparam>
  </node>
</launch>
