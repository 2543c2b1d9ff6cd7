# gps_node: the RTK receiver through gpsd (docs/jetson.md sets gpsd up), struct
# cotton_rover::gps::GpsParams (include/cotton_rover/gps/gpsd_reports.h).  Loaded into the node's
# private namespace by launch/include/sensors.launch, which overrides ~device and ~baud.
# Every key: description [unit], range (or the allowed values), default.
host: localhost               # gpsd host name or address, non-empty string, default localhost
port: 2947                    # gpsd TCP port, 1..65535, default 2947
device: any                   # receiver device to watch (gpsd's path, e.g. /dev/ttyUSB0), 'any' = every device gpsd reads, default any
baud: 0                       # ask gpsd to switch `device` to this rate [baud], 0..4000000 (0 = leave it to gpsd's autobaud), default 0
frame_id: gps_link            # frame of the antenna (urdf/cotton_rover.urdf), non-empty string, default gps_link
gst_timeout: 1.5              # a GST (the receiver's own 1-sigma errors) older than this is not used for the covariance [s], 0.1..10, default 1.5
default_sigma_h: 10.0         # horizontal sigma when gpsd gives no error estimate [m], 0.01..1000, default 10
default_sigma_v: 20.0         # vertical sigma when gpsd gives no error estimate [m], 0.01..1000, default 20
min_sigma: 0.005              # floor of every sigma [m], 0..1, default 0.005
rtk_fixed_max_sigma: 0.05     # cap of gpsd's DOP-based sigmas (epx/epy/eph, blind to RTK corrections) while RTK fixed [m], 0.001..10, default 0.05
rtk_float_max_sigma: 0.5      # the same cap while RTK float [m], 0.001..100 and >= rtk_fixed_max_sigma, default 0.5
stale_timeout: 2.0            # no report from the receiver for this long: diagnostic ERROR "stale" [s], 0.2..60, default 2
reconnect_interval: 1.0       # between attempts to reach gpsd [s], 0.1..60, default 1
diagnostic_period: 1.0        # /diagnostics period [s], 0.1..60, default 1 (read by diagnostic_updater too)
warn_period: 5.0              # at most one warning of a kind per this period [s], 0.1..600, default 5
