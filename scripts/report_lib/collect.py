"""The figures the report needs, taken out of the bag messages (bag time, seconds)."""

import math

# Pose sources of Table 2: name -> topic (nav_msgs/Odometry of base_link in map).
POSE_SOURCES = [("truth", "/ground_truth/odom"), ("fused", "/odometry/global"),
                ("rtk", "/odometry/gps")]

# The recorded topic set (docs/field_runs.md) and the sections each topic fills.
SECTIONS = {
    "/ground_truth/odom": "Table 2 (truth), map, cross-track error",
    "/odometry/global": "Table 2 (fused), map, cross-track error",
    "/odometry/gps": "Table 2 (rtk), map, cross-track error",
    "/navigation/path": "the taught path when there is no path file",
    "/drive/status": "speed and articulation plots, drive link faults",
    "/drive/command": "command plot (throttle, swashplate, articulation)",
    "/navigation/status": "speed command plot",
    "/harvest/state": "state timeline, picking table",
    "/harvest/events": "pick attempts and their outcomes, skipped bolls, warnings",
    "/gps/fix": "GPS fix quality",
    "/diagnostics": "EKF rejected messages",
    "/manipulator/status": "manipulator link faults",
}
RECORDED = [
    "/imu_link1/data", "/imu_link2/data", "/wheel_odom", "/gps/fix", "/drive/status",
    "/drive/command", "/manipulator/status", "/manipulator/command", "/odometry/local",
    "/odometry/global", "/odometry/gps", "/gps/filtered", "/localization/model_parameters",
    "/navigation/status", "/navigation/command", "/navigation/cross_track_error",
    "/navigation/path", "/harvest/state", "/harvest/events", "/harvest/structure",
    "/bolls/detections", "/diagnostics", "/tf", "/tf_static", "/camera/left/camera_info",
    "/camera/right/camera_info", "/rosout_agg",
]
OPTIONAL = {  # not in every run: why
    "/ground_truth/odom": "simulator only",
    "/ground_truth/bolls": "simulator only",
    "/camera/left/image_throttled": "images:=throttled",
    "/camera/right/image_throttled": "images:=throttled",
    "/camera/left/image_raw": "images:=full",
    "/camera/right/image_raw": "images:=full",
}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class Collector:
    """Per-topic handlers filling plain lists (nothing kept of the messages themselves)."""

    def __init__(self):
        self.poses = {name: [] for name, _ in POSE_SOURCES}
        self.drive_status, self.drive_command, self.nav_status = [], [], []
        self.manip_status, self.harvest_state, self.events = [], [], []
        self.gps_fix, self.diagnostics, self.cte = [], [], []
        self.nav_paths = []
        self.truth_bolls = []  # (t, {id: state}) of the first and the latest /ground_truth/bolls
        self.warnings = []
        self.handlers = {topic: self._pose(name) for name, topic in POSE_SOURCES}
        self.handlers.update({
            "/drive/status": self._drive_status, "/drive/command": self._drive_command,
            "/navigation/status": self._nav_status, "/manipulator/status": self._manip_status,
            "/harvest/state": self._harvest_state, "/harvest/events": self._event,
            "/gps/fix": self._fix, "/diagnostics": self._diag, "/navigation/path": self._path,
            "/navigation/cross_track_error": self._cte, "/ground_truth/bolls": self._truth_bolls,
        })

    def topics(self):
        return list(self.handlers)

    def _pose(self, name):
        def handle(m, t):
            p = m.pose.pose
            self.poses[name].append((t, p.position.x, p.position.y, yaw_of(p.orientation)))
        return handle

    @staticmethod
    def _link(link):
        return {"state": link.state, "frame_errors": link.frame_errors,
                "reconnects": link.reconnects}

    def _drive_status(self, m, t):
        self.drive_status.append({
            "t": t, "speed": m.speed, "articulation": m.articulation,
            "articulation_target": m.articulation_target, "throttle": m.throttle,
            "swashplate": m.swashplate, "faults": m.faults, "link": self._link(m.link)})

    def _drive_command(self, m, t):
        self.drive_command.append({
            "t": t, "enable": m.enable, "throttle": m.throttle, "swashplate": m.swashplate,
            "articulation": m.articulation, "speed_setpoint": m.speed_setpoint})

    def _nav_status(self, m, t):
        self.nav_status.append({"t": t, "state": m.state, "speed_command": m.speed_command,
                                "cross_track_error": m.cross_track_error})

    def _manip_status(self, m, t):
        self.manip_status.append({"t": t, "faults": m.faults, "link": self._link(m.link),
                                  "hose_count": m.hose_count})

    def _harvest_state(self, m, t):
        self.harvest_state.append({
            "t": t, "state": m.state, "fault": m.fault, "running": m.running,
            "detected": m.bolls_detected, "attempted": m.bolls_attempted,
            "picked": m.bolls_picked, "failed": m.bolls_failed, "dropped": m.bolls_dropped,
            "uncertain": m.bolls_uncertain, "distance": float(m.distance_travelled),
            "elapsed": float(m.elapsed)})

    def _event(self, m, t):
        self.events.append({"t": t, "stamp": m.header.stamp.to_sec(), "type": m.type,
                            "type_name": m.type_name, "boll_id": m.boll_id, "text": m.text})

    def _fix(self, m, t):
        self.gps_fix.append((t, m.status.status))

    def _diag(self, m, t):
        for s in m.status:
            values = {kv.key: kv.value for kv in s.values}
            if "localization" in s.name and "rejected" in values:
                self.diagnostics.append({"t": t, "name": s.name, "values": values})

    def _path(self, m, t):
        pts = [(p.pose.position.x, p.pose.position.y) for p in m.poses]
        if not self.nav_paths or self.nav_paths[-1][1] != pts:
            self.nav_paths.append((t, pts))

    def _truth_bolls(self, m, t):
        states = {b.id: b.state for b in m.bolls}
        if len(self.truth_bolls) < 2:
            self.truth_bolls.append((t, states))
        else:
            self.truth_bolls[1] = (t, states)

    def _cte(self, m, t):
        self.cte.append((t, m.data))
