# Health of one serial link between the Jetson and an Arduino controller.
uint8 STATE_DOWN=0          # port absent or closed; motion refused
uint8 STATE_CONNECTING=1    # port open, waiting for the controller's hello
uint8 STATE_UP=2            # hello received, heartbeats flowing
uint8 STATE_STALE=3         # port open but no valid frame within the timeout; motion refused

uint8 state
uint16 protocol_version     # version reported in the controller's hello (0 = unknown)
uint32 frames_received      # valid frames since the bridge started
uint32 frame_errors         # corrupt frames (bad CRC, length, type) since the bridge started
uint32 reconnects           # times the port was reopened
float32 round_trip_latency  # last heartbeat round trip [s]; NaN when unknown
float32 last_frame_age      # time since the last valid frame [s]
