# Online estimate of the vehicle model parameters (the Wan-Nelson parameter filter).
Header header
bool enabled                    # false when the parameter filter is switched off (values stay at their priors)
float64 odometry_scale          # true distance / encoder distance (1 = no slip; < 1 = wheels slipping)
float64 odometry_scale_variance
float64 slip_lateral            # lateral slip velocity per unit of speed x yaw rate [1/(rad/s)]
float64 slip_lateral_variance
geometry_msgs/Vector3 gyro_bias_imu1    # [rad/s]
geometry_msgs/Vector3 gyro_bias_imu2    # [rad/s]
float64[3] gyro_bias_variance_imu1     # [rad^2/s^2]
float64[3] gyro_bias_variance_imu2
uint32 updates                  # parameter-filter updates since start
