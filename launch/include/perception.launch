<!-- boll_detector: YOLOv3-family detection on the left image, stereo 3-D positions, tracking in
     odom; subscribes camera/{left,right}/{image_raw,camera_info}, publishes bolls/detections
     (BollDetectionArray in manipulator_link) and bolls/debug_image.  Needs TF odom -> camera
     (localization + robot_state_publisher).
     config:=FILE is the parameter file: config/boll_detector.yaml (default: the shipped fast
     model; sim.launch, demo.launch, the rostests) or config/boll_detector_field.yaml (the field
     model; rover.launch's default).  model:=PREFIX loads PREFIX.cfg, PREFIX.weights and
     PREFIX.names instead of the config's model (e.g. a full darknet YOLOv3 trained on field
     images); backend:=cuda on a Jetson whose OpenCV has CUDA (target cuda, or target:=cuda_fp16). -->
<launch>
  <arg name="respawn" default="false" doc="respawn the node 1 s after it dies (longer than the harvest's input_timeout: the restart shows as a stale input) instead of ending the launch (the fault rostest)"/>
  <arg name="config" default="$(find cotton_rover)/config/boll_detector.yaml" doc="parameter file (BollDetectorConfig)"/>
  <arg name="model" default="" doc="darknet model prefix (PREFIX.cfg/.weights/.names); empty = the config's"/>
  <arg name="backend" default="" doc="OpenCV DNN backend (default | opencv | cuda); empty = the config's"/>
  <arg name="target" default="" doc="OpenCV DNN target (cpu | cuda | cuda_fp16); empty = cuda with backend:=cuda, else the config's"/>
  <node pkg="cotton_rover" type="boll_detector" name="boll_detector"
        required="$(eval not respawn)" respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param if="$(eval model != '')" name="detector/model_cfg" value="$(arg model).cfg"/>
    <param if="$(eval model != '')" name="detector/model_weights" value="$(arg model).weights"/>
    <param if="$(eval model != '')" name="detector/class_names" value="$(arg model).names"/>
    <param if="$(eval backend != '')" name="detector/backend" value="$(arg backend)"/>
    <param if="$(eval target != '')" name="detector/target" value="$(arg target)"/>
    <param if="$(eval target == '' and backend == 'cuda')" name="detector/target" value="cuda"/>
  </node>
</launch>
