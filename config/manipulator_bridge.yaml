# manipulator_bridge node: the serial link to the manipulator controller (Arduino Mega 2560,
# docs/protocol.md).  Loaded into the node's private namespace by launch/rover.launch and
# launch/sim.launch, which override ~port and ~baud.
port: /dev/ttyACM1            # serial device or symlink of the manipulator controller, non-empty string, default /dev/ttyACM1
baud: 115200                  # serial baud rate [baud], 9600..1000000 (a termios rate), default 115200
update_rate: 100.0            # bridge cycle (read, link timers, keep-alive, write) [Hz], 50..1000, default 100
down_status_rate: 5.0         # manipulator/status rate while no status frames arrive (link down, FAULT_LINK) [Hz], 0.5..50, default 5
diagnostic_period: 1.0        # /diagnostics period [s], 0.1..60, default 1 (read by diagnostic_updater too)
warn_period: 2.0              # at most one "command refused" warning per this period [s], 0.1..600, default 2
link:
  hello_interval: 0.5         # Hello resend while CONNECTING [s], 0.05..10, default 0.5
  heartbeat_interval: 0.1     # heartbeat period while UP or STALE [s], 0.01..1, default 0.1
  stale_timeout: 0.2          # UP -> STALE (STOP sent, commands refused) without a valid frame [s], 0.05..2, default 0.2
  reconnect_initial: 0.5      # first reconnect delay after the port vanished [s], 0.05..10, default 0.5
  reconnect_max: 5.0          # the reconnect delay doubles up to this [s], 0.1..60, default 5
command_period: 0.04          # keep-alive resend period of the last command (feeds the 250 ms firmware watchdog) [s], 0.005..0.2, default 0.04
command_timeout: 0.0          # stop the keep-alive after this [s], 0..3600, default 0 = never (a MOVE must be kept alive to its end)
