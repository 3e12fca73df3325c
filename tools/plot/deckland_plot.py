#!/usr/bin/python3
"""Paper-style figures from deckland's output files (`deckland plot DIR`).

A run directory (run.json of schema deckland.run.v1 and trace.csv, written by
`deckland simulate`) gives:
  run_position   UAV and deck x, y, z over time, phases shaded, touchdown marked (Fig. 9)
  run_attitude   roll, pitch, yaw of the UAV minus the deck's during Descent and Flare
                 (Fig. 15d, e)
  run_path       the horizontal path of both vehicles, with the pad at touchdown
  run_planner    the MPC per planner cycle: the wall-clock solve time of every plan
                 (trace.csv solve_us, measured by the world around the planner's update)
                 and its QP iterations
A campaign directory (runs.csv and summary.json of schema deckland.campaign.v1, written
by `deckland campaign`) gives, per group:
  campaign_touchdowns_<group>   touchdown points on the pad outline (runs.csv
                                touchdown_x_pad_m, touchdown_y_pad_m: pad frame, x forward)
  campaign_histograms_<group>   position, horizontal velocity, roll, pitch and yaw error
                                histograms, each with its fitted N(mu, sigma^2) (Fig. 11)
and for all groups:
  campaign_success              runs, touchdowns, successes and failed criteria per group
and, for a comparison campaign, whose group names are "<setup>/<method>" (split at the
last '/', e.g. "a0.5-T5/mpc-faa"), per setup and method (Fig. 12-14):
  comparison_precision          position error boxes and the mean landing duration (Fig. 13)
  comparison_failures           successful and unsuccessful landings and the mean vertical
                                impact velocity (Fig. 14)
  comparison_attitude           roll and pitch error boxes (Fig. 12d, e)

Only Debian's python3-matplotlib and python3-numpy are used (scripts/deps).
Exit codes: 0 on success, 2 for a directory that is not a run or campaign directory or
holds a malformed file.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Polygon, Rectangle
except ImportError as e:  # pragma: no cover
    print(f"error: {e}: deckland plot needs Debian's python3-matplotlib and python3-numpy "
          "(scripts/deps installs them)", file=sys.stderr)
    sys.exit(3)

RUN_SCHEMA = "deckland.run.v1"
CAMPAIGN_SCHEMA = "deckland.campaign.v1"

PHASE_COLORS = {
    "NAVIGATION": "#cfe2f3",
    "FOLLOW": "#d9ead3",
    "LANDING": "#fce5cd",
}
UAV_COLOR = "#1f4e9e"
DECK_COLOR = "#c0392b"
TOUCHDOWN_COLOR = "#e6b800"


class InputError(Exception):
    """A file that is missing or malformed (exit code 2)."""


# ----------------------------------------------------------------------------- reading


def read_json(path, schema):
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from e
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: invalid JSON: {e.msg}") from e
    got = data.get("schema") if isinstance(data, dict) else None
    if got != schema:
        raise InputError(f"{path}: schema: expected {schema}, got {got}")
    return data


def to_float(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_csv(path, required):
    """Columns of a CSV file as {name: list of str}; checks the required names."""
    try:
        with open(path, encoding="utf-8", newline="") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise InputError(f"{path}: empty file") from None
            cols = {name: [] for name in header}
            for lineno, row in enumerate(reader, start=2):
                if not row:
                    continue
                if len(row) != len(header):
                    raise InputError(
                        f"{path}:{lineno}: expected {len(header)} fields, got {len(row)}")
                for name, value in zip(header, row):
                    cols[name].append(value)
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from e
    missing = [c for c in required if c not in cols]
    if missing:
        raise InputError(f"{path}: missing columns: {', '.join(missing)}")
    return cols


def numeric(cols, name):
    return np.array([to_float(v) for v in cols[name]], dtype=float)


def wrap_deg(a):
    """Wraps degrees to (-180, 180]."""
    w = np.mod(a + 180.0, 360.0) - 180.0
    return np.where(w == -180.0, 180.0, w)


def spans(labels, t):
    """Contiguous [t_begin, t_end) spans of equal labels."""
    out = []
    if len(labels) == 0:
        return out
    start = 0
    for i in range(1, len(labels) + 1):
        if i == len(labels) or labels[i] != labels[start]:
            t_end = t[i] if i < len(labels) else t[-1]
            out.append((labels[start], t[start], t_end))
            start = i
    return out


def save(fig, out_dir, name, fmt, written):
    path = os.path.join(out_dir, f"{name}.{fmt}")
    fig.savefig(path, format=fmt, dpi=110)
    plt.close(fig)
    written.append(path)


def safe_name(text):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text) or "group"


# ----------------------------------------------------------------------------- one run


TRACE_REQUIRED = [
    "t_s", "uav_x_m", "uav_y_m", "uav_z_m", "uav_roll_deg", "uav_pitch_deg", "uav_yaw_deg",
    "deck_x_m", "deck_y_m", "deck_z_m", "deck_roll_deg", "deck_pitch_deg", "deck_yaw_deg",
    "state", "phase", "plan_status", "mpc_iterations",
]


def shade_phases(ax, phase_spans, labelled):
    for phase, t0, t1 in phase_spans:
        color = PHASE_COLORS.get(phase)
        if color is None:
            continue
        label = None
        if phase not in labelled:
            labelled.add(phase)
            label = phase
        ax.axvspan(t0, t1, color=color, alpha=0.9, lw=0, label=label, zorder=0)


def mark_touchdown(ax, t_td, label=True):
    if t_td is not None and math.isfinite(t_td):
        ax.axvline(t_td, color=TOUCHDOWN_COLOR, lw=2.0, label="touchdown" if label else None,
                   zorder=3)


def run_title(run):
    outcome = run.get("outcome", "?")
    name = run.get("scenario_name", "run")
    return f"{name}, seed {run.get('seed', '?')}: {outcome}"


def plot_run(run_dir, out_dir, fmt):
    run = read_json(os.path.join(run_dir, "run.json"), RUN_SCHEMA)
    cols = read_csv(os.path.join(run_dir, "trace.csv"), TRACE_REQUIRED)
    t = numeric(cols, "t_s")
    if len(t) < 2:
        raise InputError(f"{os.path.join(run_dir, 'trace.csv')}: fewer than two rows")
    phases = cols["phase"]
    states = cols["state"]
    t_td = run.get("first_contact_time_s")
    t_td = float(t_td) if isinstance(t_td, (int, float)) else None
    written = []

    # Positions over time (Fig. 9).
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    phase_spans = spans(phases, t)
    labelled = set()
    for ax, axis in zip(axes, "xyz"):
        shade_phases(ax, phase_spans, labelled)
        ax.plot(t, numeric(cols, f"uav_{axis}_m"), color=UAV_COLOR, lw=1.4, label="UAV")
        ax.plot(t, numeric(cols, f"deck_{axis}_m"), color=DECK_COLOR, lw=1.2, ls="--",
                label="deck (pad centre)")
        mark_touchdown(ax, t_td, label=(axis == "x"))
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(alpha=0.3)
    # State transitions as thin lines with the state's name on the top axis.
    last_label_t = -math.inf
    for state, t0, _ in spans(states, t)[1:]:
        for ax in axes:
            ax.axvline(t0, color="0.5", lw=0.5, zorder=1)
        if t0 - last_label_t < 0.015 * (t[-1] - t[0]):
            continue  # states passed within a few planner cycles: keep the first label
        last_label_t = t0
        axes[0].annotate(state, (t0, 1.0), xycoords=("data", "axes fraction"), rotation=90,
                         fontsize=7, va="bottom", ha="center", color="0.3")
    axes[-1].set_xlabel("t [s]")
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="lower center", ncol=6, fontsize=8, frameon=False)
    fig.suptitle(run_title(run), y=0.995)
    fig.tight_layout(rect=(0, 0.04, 1, 0.95))
    save(fig, out_dir, "run_position", fmt, written)

    # Attitude differences during Descent and Flare (Fig. 15d, e).
    fig, axes = plt.subplots(3, 1, figsize=(9, 6.5), sharex=True)
    landing = np.array([s in ("descent", "flare") for s in states])
    labelled = set()
    for ax, (angle, wrap) in zip(axes, (("roll", False), ("pitch", False), ("yaw", True))):
        diff = numeric(cols, f"uav_{angle}_deg") - numeric(cols, f"deck_{angle}_deg")
        diff = wrap_deg(diff)
        shown = np.where(landing, diff, np.nan)
        for state, t0, t1 in spans(states, t):
            if state in ("descent", "flare"):
                color = "#fce5cd" if state == "descent" else "#f4cccc"
                label = None
                if state not in labelled:
                    labelled.add(state)
                    label = state
                ax.axvspan(t0, t1, color=color, lw=0, label=label, zorder=0)
        ax.plot(t, shown, color=UAV_COLOR, lw=1.3, label="UAV - deck")
        ax.axhline(0.0, color="0.4", lw=0.6)
        mark_touchdown(ax, t_td, label=(angle == "roll"))
        ax.set_ylabel(f"{angle} diff [deg]")
        ax.grid(alpha=0.3)
    if landing.any():
        t_land = t[landing]
        pad = max(0.5, 0.05 * (t_land[-1] - t_land[0]))
        t_hi = t_land[-1] + pad
        if t_td is not None and math.isfinite(t_td):
            t_hi = max(t_hi, t_td + pad)
        axes[-1].set_xlim(t_land[0] - pad, t_hi)
    else:
        axes[0].text(0.5, 0.5, "no Descent or Flare in this run", transform=axes[0].transAxes,
                     ha="center", va="center")
    axes[-1].set_xlabel("t [s]")
    axes[0].legend(loc="upper left", fontsize=8, ncol=4)
    fig.suptitle(f"Attitude of the UAV minus the deck in Descent and Flare\n{run_title(run)}")
    fig.tight_layout()
    save(fig, out_dir, "run_attitude", fmt, written)

    # Horizontal paths.
    fig, ax = plt.subplots(figsize=(7, 6.5))
    ux, uy = numeric(cols, "uav_x_m"), numeric(cols, "uav_y_m")
    dx, dy = numeric(cols, "deck_x_m"), numeric(cols, "deck_y_m")
    ax.plot(ux, uy, color=UAV_COLOR, lw=1.4, label="UAV")
    ax.plot(dx, dy, color=DECK_COLOR, lw=1.4, ls="--", label="deck (pad centre)")
    ax.plot(ux[0], uy[0], "o", color=UAV_COLOR, label="start")
    ax.plot(dx[0], dy[0], "o", color=DECK_COLOR)
    crit = run.get("success_criteria", {})
    pad_l = float(crit.get("pad_length_m", 2.5))
    pad_w = float(crit.get("pad_width_m", 1.7))
    if t_td is not None and math.isfinite(t_td):
        i = int(np.searchsorted(t, t_td))
        i = min(max(i, 0), len(t) - 1)
        yaw = math.radians(numeric(cols, "deck_yaw_deg")[i])
        ax.add_patch(Polygon(pad_corners(dx[i], dy[i], yaw, pad_l, pad_w), closed=True,
                             fill=False, color=DECK_COLOR, lw=1.2, label="pad at touchdown"))
        ax.plot(ux[i], uy[i], "*", color=TOUCHDOWN_COLOR, ms=14, mec="k", label="touchdown")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m] (east)")
    ax.set_ylabel("y [m] (north)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Horizontal paths\n{run_title(run)}")
    fig.tight_layout()
    save(fig, out_dir, "run_path", fmt, written)

    # The MPC per planner cycle: solve time (trace.csv solve_us, one value per new plan)
    # and QP iterations.
    if "solve_us" not in cols:
        raise InputError(f"{os.path.join(run_dir, 'trace.csv')}: missing column solve_us "
                         "(a trace of an older deckland: run deckland simulate again)")
    fig, (ax, axi) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True,
                                  gridspec_kw={"height_ratios": (2, 1)})
    planned = np.array([s in ("planned", "fallback") for s in cols["plan_status"]])
    solve_ms = numeric(cols, "solve_us") * 1e-3
    has = np.isfinite(solve_ms)
    for a in (ax, axi):
        shade_phases(a, phase_spans, set())
        mark_touchdown(a, t_td, label=(a is ax))
        a.grid(alpha=0.3)
    ax.plot(t[has], solve_ms[has], ".", ms=2.5, color=DECK_COLOR,
            label=f"solve time of each plan ({int(has.sum())} plans)")
    if has.any():
        med = float(np.median(solve_ms[has]))
        p99 = float(np.percentile(solve_ms[has], 99))
        ax.axhline(med, color="k", lw=0.8, ls="--", label=f"median {med:.2f} ms")
        ax.text(0.01, 0.97, f"median {med:.2f} ms, p99 {p99:.2f} ms, max "
                f"{float(solve_ms[has].max()):.2f} ms (steady_clock around the planner's "
                "update)", transform=ax.transAxes, va="top", fontsize=8,
                bbox=dict(facecolor="white", alpha=0.8, lw=0))
        ax.set_ylim(0, max(1e-3, float(np.percentile(solve_ms[has], 99.5))) * 1.35)
    ax.set_ylabel("MPC solve time [ms]")
    ax.legend(loc="upper right", fontsize=8)
    iters = numeric(cols, "mpc_iterations")
    axi.plot(t[planned], iters[planned], ".", ms=2.5, color=UAV_COLOR)
    axi.set_ylabel("QP iterations")
    axi.set_xlabel("t [s]")
    ax.set_title(f"MPC solve time per planner cycle\n{run_title(run)}")
    fig.tight_layout()
    save(fig, out_dir, "run_planner", fmt, written)
    return written


def pad_corners(cx, cy, yaw, length, width):
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for lx, ly in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
        px, py = 0.5 * length * lx, 0.5 * width * ly
        pts.append((cx + c * px - s * py, cy + s * px + c * py))
    return pts


# ----------------------------------------------------------------------------- campaigns


RUNS_REQUIRED = [
    "group", "method", "group_index", "run_index", "seed", "touchdown", "success", "outcome",
    "position_error_m", "horizontal_velocity_error_mps", "vertical_impact_velocity_mps",
    "roll_error_deg", "pitch_error_deg", "yaw_error_deg", "landing_duration_s",
]

# The touchdown point in the pad frame (x forward, y left) [m]; absent in a runs.csv of an
# older deckland.
TOUCHDOWN_XY = ("touchdown_x_pad_m", "touchdown_y_pad_m")

HISTOGRAMS = [
    ("position_error_m", "position error [m]"),
    ("horizontal_velocity_error_mps", "horizontal velocity error [m/s]"),
    ("roll_error_deg", "roll error [deg]"),
    ("pitch_error_deg", "pitch error [deg]"),
    ("yaw_error_deg", "yaw error [deg]"),
]


def normal_fit(values):
    """Normal fit: the sample mean and the sample standard deviation (ddof 1)."""
    v = values[np.isfinite(values)]
    if len(v) == 0:
        return math.nan, math.nan, 0
    sigma = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
    return float(np.mean(v)), sigma, len(v)


def fmt_fit(mu, sigma):
    def short(x):
        return f"{x:.3g}" if abs(x) < 100 else f"{x:.0f}"

    return f"N({short(mu)}, {short(sigma)}$^2$)"


class Campaign:
    def __init__(self, cdir):
        self.summary = read_json(os.path.join(cdir, "summary.json"), CAMPAIGN_SCHEMA)
        self.cols = read_csv(os.path.join(cdir, "runs.csv"), RUNS_REQUIRED)
        self.has_touchdown_xy = all(k in self.cols for k in TOUCHDOWN_XY)
        self.name = self.summary.get("campaign", "campaign")
        crit = self.summary.get("success_criteria") or {}
        self.pad_l = float(crit.get("pad_length_m", 2.5))
        self.pad_w = float(crit.get("pad_width_m", 1.7))
        self.pad_margin = float(crit.get("pad_margin_m", 0.0))
        # Groups in file order (summary.json), then any group only in runs.csv.
        self.groups = [(g["name"], g.get("method", "")) for g in self.summary.get("groups", [])]
        for g, m in zip(self.cols["group"], self.cols["method"]):
            if (g, m) not in self.groups:
                self.groups.append((g, m))

    def rows(self, group, method):
        return [i for i, (g, m) in enumerate(zip(self.cols["group"], self.cols["method"]))
                if g == group and m == method]

    def values(self, idx, name, touched_down=True):
        out = []
        for i in idx:
            if touched_down and self.cols["touchdown"][i] != "1":
                continue
            out.append(to_float(self.cols[name][i]))
        return np.array(out, dtype=float)


def plot_touchdowns(c, group, method, idx, out_dir, fmt, written):
    fig, ax = plt.subplots(figsize=(6.5, 5))
    ax.add_patch(Rectangle((-c.pad_l / 2, -c.pad_w / 2), c.pad_l, c.pad_w, fill=True,
                           facecolor="#eeeeee", edgecolor="k", lw=1.5,
                           label=f"pad {c.pad_l:g} m x {c.pad_w:g} m"))
    if c.pad_margin > 0:
        ax.add_patch(Rectangle((-c.pad_l / 2 + c.pad_margin, -c.pad_w / 2 + c.pad_margin),
                               c.pad_l - 2 * c.pad_margin, c.pad_w - 2 * c.pad_margin,
                               fill=False, edgecolor="k", ls=":", lw=1.0,
                               label="success margin"))
    td = [i for i in idx if c.cols["touchdown"][i] == "1"]
    success = np.array([c.cols["success"][i] == "1" for i in td], dtype=bool)
    x = np.array([to_float(c.cols["touchdown_x_pad_m"][i]) for i in td], dtype=float)
    y = np.array([to_float(c.cols["touchdown_y_pad_m"][i]) for i in td], dtype=float)
    ax.plot(x[success], y[success], "o", ms=4, color=UAV_COLOR, label="success")
    ax.plot(x[~success], y[~success], "x", ms=6, color=DECK_COLOR, label="failed")
    if len(td) > 0 and np.isfinite(x).any():
        mx, my = float(np.nanmean(x)), float(np.nanmean(y))
        ax.plot(mx, my, "D", ms=6, mfc="none", mec="k", label=f"mean ({mx:+.2f}, {my:+.2f}) m")
    ax.plot(0, 0, "+", color="k", ms=12)
    ax.set_aspect("equal")
    lim = max(c.pad_l, c.pad_w) * 0.5 + 0.4
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim * 0.85, lim * 0.85)
    ax.set_xlabel("pad x [m] (forward)")
    ax.set_ylabel("pad y [m] (left)")
    n_td = len(success)
    ax.set_title(f"Touchdowns on the pad: {group} ({method})\n"
                 f"{n_td} touchdowns of {len(idx)} runs, {int(success.sum())} successes")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    save(fig, out_dir, f"campaign_touchdowns_{safe_name(group)}", fmt, written)


def plot_histograms(c, group, method, idx, out_dir, fmt, written):
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    for ax, (name, label) in zip(axes.flat, HISTOGRAMS):
        v = c.values(idx, name)
        v = v[np.isfinite(v)]
        mu, sigma, n = normal_fit(v)
        if n == 0:
            ax.text(0.5, 0.5, "no touchdowns", transform=ax.transAxes, ha="center")
            ax.set_xlabel(label)
            continue
        bins = max(5, min(25, int(math.sqrt(n)) + 3))
        ax.hist(v, bins=bins, density=True, color="#9fc5e8", edgecolor="#3d85c6",
                label=f"{n} touchdowns")
        if sigma > 0:
            lo, hi = min(v.min(), mu - 3.5 * sigma), max(v.max(), mu + 3.5 * sigma)
            x = np.linspace(lo, hi, 300)
            pdf = np.exp(-0.5 * ((x - mu) / sigma) ** 2) / (sigma * math.sqrt(2 * math.pi))
            ax.plot(x, pdf, color=DECK_COLOR, lw=2, label=fmt_fit(mu, sigma))
        else:
            ax.axvline(mu, color=DECK_COLOR, lw=2, label=fmt_fit(mu, sigma))
        ax.set_xlabel(label)
        ax.set_ylabel("density")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    # Sixth panel: the outcome of every run.
    ax = axes.flat[5]
    outcomes = [c.cols["outcome"][i] for i in idx]
    names = sorted(set(outcomes), key=lambda o: (o != "success", o))
    counts = [outcomes.count(o) for o in names]
    colors = ["#6aa84f" if o == "success" else "#cc4125" for o in names]
    bars = ax.bar(range(len(names)), counts, color=colors)
    ax.bar_label(bars, fontsize=8)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("runs")
    ax.set_title("outcome", fontsize=9)
    fig.suptitle(f"Touchdown errors, {c.name}: {group} ({method}), normal fits N(mu, sigma$^2$)")
    fig.tight_layout()
    save(fig, out_dir, f"campaign_histograms_{safe_name(group)}", fmt, written)


def plot_success(c, out_dir, fmt, written):
    fig, ax = plt.subplots(figsize=(max(6, 1.6 * len(c.groups) + 3), 4.5))
    labels = [f"{g}\n({m})" for g, m in c.groups]
    width = 0.26
    x = np.arange(len(c.groups))
    runs, tds, succ = [], [], []
    for g, m in c.groups:
        idx = c.rows(g, m)
        runs.append(len(idx))
        tds.append(sum(c.cols["touchdown"][i] == "1" for i in idx))
        succ.append(sum(c.cols["success"][i] == "1" for i in idx))
    for off, vals, lab, col in ((-width, runs, "runs", "#b7b7b7"),
                                (0.0, tds, "touchdowns", "#9fc5e8"),
                                (width, succ, "successes", "#6aa84f")):
        bars = ax.bar(x + off, vals, width, label=lab, color=col)
        ax.bar_label(bars, fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("count")
    ax.set_title(f"Success counts, {c.name}")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out_dir, "campaign_success", fmt, written)


def split_comparison_group(name):
    """(setup, method) of a comparison group "<setup>/<method>" (split at the last '/')."""
    setup, _, method = name.rpartition("/")
    return setup, method


def is_comparison(c):
    return any("/" in g for g, _ in c.groups)


METHOD_COLORS = {"mpc-faa": "#3d85c6", "mpc-nofaa": "#e69138", "mpc-no-faa": "#e69138",
                 "mpc-ne": "#6aa84f"}
PALETTE = ["#a64d79", "#999999", "#45818e", "#bf9000"]


def plot_comparison(c, out_dir, fmt, written):
    setups, methods, cells = [], [], {}
    for g, m in c.groups:
        if "/" not in g:
            continue  # a group outside the comparison
        s, meth = split_comparison_group(g)
        if s not in setups:
            setups.append(s)
        if meth not in methods:
            methods.append(meth)
        cells.setdefault((s, meth), []).extend(c.rows(g, m))
    colors = {}
    for k, m in enumerate(methods):
        colors[m] = METHOD_COLORS.get(m, PALETTE[k % len(PALETTE)])
    n_m = len(methods)
    width = 0.8 / n_m
    x = np.arange(len(setups))

    def pos(j, k):
        return j - 0.4 + width * (k + 0.5)

    def axis_setups(ax, ylabel):
        ax.set_xticks(x)
        ax.set_xticklabels(setups, rotation=20, ha="right", fontsize=8)
        ax.set_ylabel(ylabel)
        ax.grid(axis="y", alpha=0.3)
        ax.set_xlim(-0.6, len(setups) - 0.4)

    def legend(ax, extra=()):
        handles = [Rectangle((0, 0), 1, 1, color=colors[m]) for m in methods]
        labels = list(methods)
        for h, lab in extra:
            handles.append(h)
            labels.append(lab)
        ax.legend(handles, labels, fontsize=8, ncol=min(4, len(labels)))

    def boxes(ax, metric, label):
        """Distribution over the touchdowns of every (setup, method)."""
        for k, m in enumerate(methods):
            data, where = [], []
            for j, s in enumerate(setups):
                v = c.values(cells.get((s, m), []), metric)
                v = v[np.isfinite(v)]
                if len(v) == 0:
                    continue
                data.append(v)
                where.append(pos(j, k))
            if data:
                bp = ax.boxplot(data, positions=where, widths=width * 0.8, patch_artist=True,
                                manage_ticks=False, showfliers=True,
                                medianprops=dict(color="k"), flierprops=dict(markersize=2))
                for patch in bp["boxes"]:
                    patch.set_facecolor(colors[m])
                    patch.set_alpha(0.8)
        axis_setups(ax, label)
        legend(ax)

    def mean_bars(ax, metric, label):
        """Mean and sample standard deviation over the touchdowns."""
        top = 0.0
        for k, m in enumerate(methods):
            for j, s in enumerate(setups):
                v = c.values(cells.get((s, m), []), metric)
                v = v[np.isfinite(v)]
                if len(v) == 0:
                    ax.text(pos(j, k), 0, "n/a", ha="center", va="bottom", fontsize=7)
                    continue
                mean = float(np.mean(v))
                sd = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
                ax.bar(pos(j, k), mean, width * 0.9, yerr=sd, capsize=3, color=colors[m],
                       ecolor="0.25")
                ax.text(pos(j, k), max(mean, mean + sd), f"{mean:.2f}\n", ha="center",
                        va="bottom", fontsize=7, linespacing=0.9)
                top = max(top, mean + sd, mean)
        axis_setups(ax, label)
        if top > 0:
            ax.set_ylim(0, top * 1.35)
        legend(ax)

    runs_per = sorted({len(v) for v in cells.values()})
    per = f", {runs_per[0]} runs per setup and method" if len(runs_per) == 1 else ""
    height = 7.5
    fig_w = max(7.5, 0.9 * len(setups) * n_m + 3)

    # Fig. 13: landing precision and landing duration.
    fig, axes = plt.subplots(2, 1, figsize=(fig_w, height))
    boxes(axes[0], "position_error_m", "position error [m]")
    axes[0].set_title("Touchdown distance from the pad centre")
    mean_bars(axes[1], "landing_duration_s", "landing duration [s]")
    axes[1].set_title("Mean landing manoeuvre duration (error bar: sample std)")
    fig.suptitle(f"{c.name}: precision and duration per setup and method{per}")
    fig.tight_layout()
    save(fig, out_dir, "comparison_precision", fmt, written)

    # Fig. 14: unsuccessful landings and touchdown velocity.
    fig, axes = plt.subplots(2, 1, figsize=(fig_w, height))
    ax = axes[0]
    for k, m in enumerate(methods):
        for j, s in enumerate(setups):
            idx = cells.get((s, m), [])
            if not idx:
                continue
            ok = sum(c.cols["success"][i] == "1" for i in idx)
            bad = len(idx) - ok
            ax.bar(pos(j, k), ok, width * 0.9, color=colors[m], alpha=0.45)
            b = ax.bar(pos(j, k), bad, width * 0.9, bottom=ok, color=colors[m], hatch="///",
                       edgecolor="k", lw=0.6)
            ax.text(pos(j, k), len(idx), f"{bad}", ha="center", va="bottom", fontsize=7,
                    fontweight="bold" if bad else None)
    axis_setups(ax, "runs")
    legend(ax, [(Rectangle((0, 0), 1, 1, fc="0.8", alpha=0.45), "successful"),
                (Rectangle((0, 0), 1, 1, fc="0.8", hatch="///", ec="k"),
                 "unsuccessful (number on top)")])
    ax.set_title("Successful and unsuccessful landings")
    ax.set_ylim(0, max([len(v) for v in cells.values()] + [1]) * 1.3)
    mean_bars(axes[1], "vertical_impact_velocity_mps", "vertical impact velocity [m/s]")
    axes[1].set_title("Mean touchdown velocity along the pad normal (error bar: sample std)")
    fig.suptitle(f"{c.name}: failures and impact velocity per setup and method{per}")
    fig.tight_layout()
    save(fig, out_dir, "comparison_failures", fmt, written)

    # Fig. 12d, e: attitude synchronisation.
    fig, axes = plt.subplots(2, 1, figsize=(fig_w, height))
    boxes(axes[0], "roll_error_deg", "roll error [deg]")
    axes[0].set_title("Roll of the UAV minus the deck at touchdown")
    boxes(axes[1], "pitch_error_deg", "pitch error [deg]")
    axes[1].set_title("Pitch of the UAV minus the deck at touchdown")
    for a in axes:
        a.axhline(0.0, color="0.4", lw=0.6)
    fig.suptitle(f"{c.name}: attitude errors per setup and method{per}")
    fig.tight_layout()
    save(fig, out_dir, "comparison_attitude", fmt, written)


def plot_campaign(cdir, out_dir, fmt):
    c = Campaign(cdir)
    written = []
    if not c.has_touchdown_xy:
        print(f"warning: {os.path.join(cdir, 'runs.csv')} has no touchdown_x_pad_m, "
              "touchdown_y_pad_m (an older deckland): no touchdown figures; run the "
              "campaign again for them", file=sys.stderr)
    for g, m in c.groups:
        idx = c.rows(g, m)
        if not idx:
            continue
        if c.has_touchdown_xy:
            plot_touchdowns(c, g, m, idx, out_dir, fmt, written)
        plot_histograms(c, g, m, idx, out_dir, fmt, written)
    plot_success(c, out_dir, fmt, written)
    if is_comparison(c):
        plot_comparison(c, out_dir, fmt, written)
    return written


# ----------------------------------------------------------------------------- main


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="run directory (run.json, trace.csv) or campaign directory "
                                "(runs.csv, summary.json)")
    ap.add_argument("--out", help="output directory (default: DIR/figures)")
    ap.add_argument("--format", choices=("png", "svg"), default="png")
    args = ap.parse_args(argv)
    out_dir = args.out or os.path.join(args.dir, "figures")
    try:
        if os.path.isfile(os.path.join(args.dir, "run.json")):
            kind = "run"
        elif os.path.isfile(os.path.join(args.dir, "summary.json")):
            kind = "campaign"
        else:
            raise InputError(f"{args.dir}: neither a run directory (run.json, trace.csv) nor a "
                             "campaign directory (runs.csv, summary.json)")
        os.makedirs(out_dir, exist_ok=True)
        plt.rcParams.update({"font.size": 9, "svg.hashsalt": "deckland"})
        if kind == "run":
            written = plot_run(args.dir, out_dir, args.format)
        else:
            written = plot_campaign(args.dir, out_dir, args.format)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
