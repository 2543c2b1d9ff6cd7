"""The report's PNG plots (matplotlib, Agg backend).  Each function returns PNG bytes or None when
it has nothing to draw."""

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .path_error import ROW  # noqa: E402

SOURCE_COLOURS = {"truth": "tab:green", "fused": "tab:blue", "rtk": "tab:orange"}


def _png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    plt.close(fig)
    return buf.getvalue()


def track_map(path, tracks, poses):
    """The taught path and each source's driven track (grey: every pose), its counted samples
    coloured by path error.  tracks: {source: [on-path sample dicts]}, poses: {source: [(t, x, y,
    yaw)]}."""
    sources = [s for s in poses if poses[s]]
    if path is None and not sources:
        return None
    n = max(1, len(sources))
    fig, axes = plt.subplots(n, 1, figsize=(11, 3.2 * n + 0.6), squeeze=False)
    errors = [abs(p["error"]) for s in sources for p in tracks.get(s, [])]
    vmax = max(errors + [0.05])
    for ax, source in zip(axes[:, 0], sources or [None]):
        if path is not None:
            ax.plot(path.xs, path.ys, "-", color="0.55", lw=1.2, label="taught path")
            ax.plot(path.xs[:1], path.ys[:1], "o", color="0.3", ms=5, label="path start")
        if source is not None:
            raw = poses[source]
            ax.plot([p[1] for p in raw], [p[2] for p in raw], "-", color="0.8", lw=0.8,
                    label="%s: every pose" % source)
            pts = tracks.get(source, [])
            if pts:
                sc = ax.scatter([p["x"] for p in pts], [p["y"] for p in pts],
                                c=[abs(p["error"]) for p in pts], cmap="viridis", vmin=0.0,
                                vmax=vmax, s=6, label="%s: counted samples" % source)
                fig.colorbar(sc, ax=ax, label="path error [m]", pad=0.01)
            ax.set_title("%s: driven track coloured by path error" % source, fontsize=10)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("map x [m]")
        ax.set_ylabel("map y [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return _png(fig)


def cross_track(path, tracks):
    """Signed path error against the distance along the path, rows and turns shaded."""
    sources = [s for s in tracks if tracks[s]]
    if not sources:
        return None
    fig, ax = plt.subplots(figsize=(11, 3.8))
    if path is not None and path.has_segments():
        for label, kind, s0, s1 in path.segment_ranges():
            ax.axvspan(s0, s1, color="tab:olive" if kind == ROW else "tab:red",
                       alpha=0.10 if kind == ROW else 0.14, lw=0)
            ax.text(0.5 * (s0 + s1), 1.0, label, transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=8)
    for s in sources:
        pts = tracks[s]
        ax.plot([p["along"] for p in pts], [p["signed"] for p in pts], ".", ms=2,
                color=SOURCE_COLOURS.get(s), label=s)
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xlabel("distance along the taught path [m]")
    ax.set_ylabel("path error [m] (+ = left)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8, markerscale=4)
    fig.tight_layout()
    return _png(fig)


def drive(t0, drive_status, drive_command, nav_status):
    """Speed, articulation and commands against time."""
    if not (drive_status or drive_command or nav_status):
        return None
    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True)

    def series(rows, key):
        return [r["t"] - t0 for r in rows], [r[key] for r in rows]

    ax = axes[0]
    if drive_status:
        ax.plot(*series(drive_status, "speed"), lw=1, label="speed (drive/status)")
    if nav_status:
        ax.plot(*series(nav_status, "speed_command"), lw=1, label="speed command (navigation)")
    if drive_command:
        ax.plot(*series(drive_command, "speed_setpoint"), lw=0.8, ls="--",
                label="speed set-point (drive/command)")
    ax.set_ylabel("speed [m/s]")
    ax = axes[1]
    if drive_status:
        t, v = series(drive_status, "articulation")
        ax.plot(t, np.degrees(v), lw=1, label="measured")
        t, v = series(drive_status, "articulation_target")
        ax.plot(t, np.degrees(v), lw=0.8, label="target (drive/status)")
    if drive_command:
        t, v = series(drive_command, "articulation")
        ax.plot(t, np.degrees(v), lw=0.8, ls="--", label="command (drive/command)")
    ax.set_ylabel("articulation [deg]")
    ax = axes[2]
    if drive_command:
        ax.plot(*series(drive_command, "throttle"), lw=1, label="throttle command")
        ax.plot(*series(drive_command, "swashplate"), lw=1, label="swashplate command")
    if drive_status:
        ax.plot(*series(drive_status, "swashplate"), lw=0.8, ls=":", label="swashplate applied")
    ax.set_ylabel("command [1]")
    ax.set_xlabel("bag time [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return _png(fig)


def harvest_timeline(t0, spans, attempts):
    """The state machine's states against time, pick attempts marked by outcome."""
    if not spans:
        return None
    names = []
    for _, _, s in spans:
        if s not in names:
            names.append(s)
    fig, ax = plt.subplots(figsize=(11, 1.2 + 0.28 * len(names)))
    cmap = plt.get_cmap("tab20")
    for a, b, s in spans:
        k = names.index(s)
        ax.barh(k, max(b - a, 1e-3), left=a - t0, height=0.7, color=cmap(k % 20))
    colours = {"picked": "tab:green"}
    for a in attempts:
        ax.axvline(a["start"] - t0, color=colours.get(a["outcome"], "tab:red"), lw=0.6, alpha=0.6)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("bag time [s]  (lines: pick attempts, green = picked, red = not)")
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    return _png(fig)


def health(t0, fixes, diags, drive_status, manip_status):
    """GPS fix status, EKF rejections and link states against time."""
    panels = [p for p in (fixes, diags, drive_status or manip_status) if p]
    if not panels:
        return None
    fig, axes = plt.subplots(len(panels), 1, figsize=(11, 2.4 * len(panels) + 0.4),
                             sharex=True, squeeze=False)
    axes = list(axes[:, 0])
    if fixes:
        ax = axes.pop(0)
        ax.step([t - t0 for t, _ in fixes], [s for _, s in fixes], where="post", lw=1)
        ax.set_yticks([-1, 0, 1, 2])
        ax.set_yticklabels(["none", "fix", "float/SBAS", "RTK fixed"], fontsize=8)
        ax.set_ylim(-1.5, 2.5)
        ax.set_title("GPS fix status (/gps/fix)", fontsize=9)
        ax.grid(True, alpha=0.3)
    if diags:
        ax = axes.pop(0)
        by_name = {}
        for d in diags:
            try:
                v = float(d["values"]["rejected"])
            except ValueError:
                continue
            by_name.setdefault(d["name"], ([], []))
            by_name[d["name"]][0].append(d["t"] - t0)
            by_name[d["name"]][1].append(v)
        for name, (t, v) in sorted(by_name.items()):
            ax.step(t, v, where="post", lw=1, label=name)
        ax.set_ylabel("rejected [msgs]")
        ax.set_title("EKF rejected messages, cumulative (/diagnostics)", fontsize=9)
        ax.legend(loc="upper left", fontsize=7)
        ax.grid(True, alpha=0.3)
    if drive_status or manip_status:
        ax = axes.pop(0)
        for rows, name in ((drive_status, "drive"), (manip_status, "manipulator")):
            if rows:
                ax.step([r["t"] - t0 for r in rows], [r["link"]["state"] for r in rows],
                        where="post", lw=1, label=name + " link")
        ax.set_yticks([0, 1, 2, 3])
        ax.set_yticklabels(["DOWN", "CONNECTING", "UP", "STALE"], fontsize=8)
        ax.set_title("serial link state (LinkStatus)", fontsize=9)
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.axes[-1].set_xlabel("bag time [s]")
    fig.tight_layout()
    return _png(fig)
