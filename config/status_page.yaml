# status_page node: the operator's status page served by the rover (docs/operator.md), struct
# cotton_rover::operator_view::StatusPageParams (include/cotton_rover/operator_view/access.h).
# Loaded into the node's private namespace by rover.launch (status_page_bind overrides ~bind_address).
# Plain HTTP on the rover's own network: never forward this port to another network.
# Every key: description [unit], range (or the allowed values), default.
bind_address: 127.0.0.1       # IPv4 address of the interface served on: the rover's Wi-Fi address (e.g. 10.42.0.1) for a phone, 127.0.0.1 = the Jetson only; never 0.0.0.0 on a rover with a second network (cellular, the farm's LAN), default 127.0.0.1
port: 8080                    # TCP port, 1..65535, default 8080
token_file: ~/.ros/cotton_rover/status_page_token  # file whose first line is the command token (chmod 600; never in git); 'none', a missing or an empty file = read-only page, non-empty, default ~/.ros/cotton_rover/status_page_token
min_token_length: 16          # a shorter token stops the node at start [characters], 8..4096, default 16
max_wrong_tokens: 5           # wrong tokens a client may send within wrong_token_window; one more locks it out, 1..1000, default 5
wrong_token_window: 60.0      # window of the wrong tokens [s], 1..86400, default 60
lockout: 60.0                 # a locked-out client gets 429 for every command this long, the right token too [s], 1..86400, default 60
max_clients: 64               # client addresses the limiter remembers (the least recent forgotten first), 1..100000, default 64
refresh_period: 1.0           # the page fetches the status this often [s], 0.2..60, default 1
stale_after: 3.0              # an input silent this long is listed as a problem [s], 0.5..600, default 3
harvest_ns: /harvest          # the harvest node's services pause, resume, stop (std_srvs/Trigger), a global namespace, default /harvest
service_timeout: 2.0          # wait this long for a harvest service before answering 503 [s], 0.1..30, default 2
max_events: 8                 # latest harvest/events shown (picks, skips, faults, commands, warnings; not transitions nor detections), 0..100, default 8
pose_topic: /odometry/global  # nav_msgs/Odometry whose twist is the speed shown, non-empty, default /odometry/global
gps_topic: /gps/fix           # sensor_msgs/NavSatFix shown as the GPS fix, non-empty, default /gps/fix
