#!/usr/bin/python3
"""ctest driver for the figures (`deckland plot`) and the replay page (`deckland replay`).

  viz_test.py fixture  --deckland BIN --work DIR   a short real run and a tiny comparison
                                                   campaign, made by the built binary
  viz_test.py plot-run      --deckland BIN --work DIR
  viz_test.py plot-campaign --deckland BIN --work DIR
  viz_test.py plot-comparison --deckland BIN --work DIR   a synthetic comparison campaign
                                                          (runs.csv, summary.json) written
                                                          here, 2 setups x 3 methods
  viz_test.py replay        --deckland BIN --work DIR   the page in headless Chromium

Exit codes: 0 pass, 1 fail, 77 skip (ctest SKIP_RETURN_CODE) when a tool is genuinely
absent (Debian's python3-matplotlib, chromium or libjs-three; scripts/deps installs them).
Only the standard library is used here; the figures' pixels are read with matplotlib,
which the plot tests need anyway.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
PYTHON = "/usr/bin/python3"
THREE_DIR = "/usr/share/javascript/three"

# A short landing: the UAV starts above the pad in FOLLOW (the §5.6 landing-only start)
# over a drifting boat in a Slight sea, so the run is a few simulated seconds long and the
# boat still rocks visibly.
SCENARIO = """\
name: viz-test
description: deckland plot/replay test, landing-only start over a drifting boat, Slight sea
method: mpc-faa
start_phase: follow
time_limit_s: 40
seed: 3
sea: {amplitude_m: 0.17, period_s: 3.5}
usv: {mode: drift, current_mps: [0.3, 0.1]}
"""

# Two methods on one setup, named "<setup>/<method>": the comparison figures (Fig. 12-14)
# are drawn too.
CAMPAIGN = """\
name: viz-test-campaign
description: deckland plot test, 2 methods x 2 runs on one setup
seed: 5
runs: 2
groups:
  - name: slight/mpc-faa
    scenario: scenario.yaml
    set: {method: mpc-faa}
  - name: slight/mpc-nofaa
    scenario: scenario.yaml
    set: {method: mpc-no-faa}
"""

COMPARISON_FIGURES = ("comparison_precision", "comparison_failures", "comparison_attitude")


class Failure(Exception):
    pass


class Skip(Exception):
    pass


def run(cmd, timeout=300, check=True):
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=timeout)
    if p.stdout:
        print(p.stdout, end="" if p.stdout.endswith("\n") else "\n")
    if p.stderr:
        print(p.stderr, end="" if p.stderr.endswith("\n") else "\n", file=sys.stderr)
    if check and p.returncode != 0:
        raise Failure(f"{cmd[0]} exited with {p.returncode}")
    return p


def need_matplotlib():
    if not os.path.exists(PYTHON):
        raise Skip(f"{PYTHON} not found (Debian's python3; scripts/deps installs it)")
    p = subprocess.run([PYTHON, "-c", "import matplotlib, numpy"], capture_output=True)
    if p.returncode != 0:
        raise Skip("Debian's python3-matplotlib / python3-numpy are not installed "
                   "(scripts/deps installs them)")


def check(cond, what):
    if not cond:
        raise Failure(what)
    print(f"ok: {what}")


# ----------------------------------------------------------------------------- fixture


def fixture(args):
    work = args.work
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    with open(os.path.join(work, "scenario.yaml"), "w") as f:
        f.write(SCENARIO)
    with open(os.path.join(work, "campaign.yaml"), "w") as f:
        f.write(CAMPAIGN)
    run([args.deckland, "simulate", os.path.join(work, "scenario.yaml"), "--out",
         os.path.join(work, "run")])
    run([args.deckland, "campaign", os.path.join(work, "campaign.yaml"), "--out",
         os.path.join(work, "campaign"), "--jobs", "2", "--quiet"])
    for p in ("run/run.json", "run/trace.csv", "run/plan.csv", "campaign/runs.csv",
              "campaign/summary.json"):
        check(os.path.getsize(os.path.join(work, p)) > 0, f"the fixture wrote {p}")


# ----------------------------------------------------------------------------- images


def image_stats(path):
    """(width, height, fraction of pixels far from the most common colour, distinct colours)."""
    import numpy as np
    import matplotlib.image as mpimg

    img = mpimg.imread(path)
    if img.dtype != np.uint8:
        img = np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)
    rgb = img[:, :, :3].reshape(-1, 3).astype(np.int32)
    keys = (rgb[:, 0] >> 3) << 10 | (rgb[:, 1] >> 3) << 5 | (rgb[:, 2] >> 3)
    values, counts = np.unique(keys, return_counts=True)
    mode = rgb[keys == values[np.argmax(counts)]][0]
    far = np.abs(rgb - mode).sum(axis=1) > 48
    return img.shape[1], img.shape[0], float(far.mean()), int(len(values))


def check_figure(path, min_bytes=8000):
    check(os.path.isfile(path), f"{os.path.basename(path)} exists")
    size = os.path.getsize(path)
    check(size >= min_bytes, f"{os.path.basename(path)} has {size} bytes (>= {min_bytes})")
    if path.endswith(".png"):
        w, h, ink, colors = image_stats(path)
        check(w >= 400 and h >= 300, f"{os.path.basename(path)} is {w} x {h} px")
        check(ink > 0.02, f"{os.path.basename(path)}: {100 * ink:.1f} % of the pixels are drawn")
        check(colors >= 8, f"{os.path.basename(path)}: {colors} distinct colours")
    else:
        with open(path) as f:
            text = f.read()
        check("<svg" in text and text.count("<path") >= 20,
              f"{os.path.basename(path)} is an SVG with {text.count('<path')} paths")


def plot_run(args):
    need_matplotlib()
    run_dir = os.path.join(args.work, "run")
    out = os.path.join(args.work, "figures-run")
    shutil.rmtree(out, ignore_errors=True)
    run([args.deckland, "plot", run_dir, "--out", out])
    for name in ("run_position", "run_attitude", "run_path", "run_planner"):
        check_figure(os.path.join(out, name + ".png"))
    # The solve-time panel has real per-cycle values: trace.csv solve_us on planning rows.
    with open(os.path.join(run_dir, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    planned = [r for r in rows if r["plan_status"] in ("planned", "fallback")]
    finite = [float(r["solve_us"]) for r in planned if math.isfinite(float(r["solve_us"]))]
    check(planned and len(finite) == len(planned) and min(finite) > 0,
          f"solve_us is finite and positive on all {len(planned)} planning rows")
    svg = os.path.join(args.work, "figures-run-svg")
    shutil.rmtree(svg, ignore_errors=True)
    run([args.deckland, "plot", run_dir, "--out", svg, "--format", "svg"])
    check_figure(os.path.join(svg, "run_position.svg"))
    # Not a run or campaign directory: a clear error, exit code 2.
    p = run([args.deckland, "plot", args.work, "--out", out], check=False)
    check(p.returncode == 2 and "neither a run directory" in p.stderr,
          "plot of a directory without outputs fails with exit code 2 and says why")


def plot_campaign(args):
    need_matplotlib()
    cdir = os.path.join(args.work, "campaign")
    out = os.path.join(args.work, "figures-campaign")
    shutil.rmtree(out, ignore_errors=True)
    run([args.deckland, "plot", cdir, "--out", out])
    with open(os.path.join(cdir, "summary.json")) as f:
        summary = json.load(f)
    for g in summary["groups"]:
        safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", g["name"])
        check_figure(os.path.join(out, f"campaign_histograms_{safe}.png"))
        check_figure(os.path.join(out, f"campaign_touchdowns_{safe}.png"))
    for name in ("campaign_success",) + COMPARISON_FIGURES:
        check_figure(os.path.join(out, name + ".png"))
    # The touchdown points are runs.csv's pad-frame columns.
    with open(os.path.join(cdir, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        if r["touchdown"] == "1":
            x, y = float(r["touchdown_x_pad_m"]), float(r["touchdown_y_pad_m"])
            check(abs(math.hypot(x, y) - float(r["position_error_m"])) < 1e-4,
                  f"run {r['group']} #{r['run_index']}: touchdown ({x:.3f}, {y:.3f}) m in the "
                  f"pad frame is {r['position_error_m']} m from the centre")


# ----------------------------------------------------------------------------- comparison

METHODS = ("mpc-faa", "mpc-nofaa", "mpc-ne")
SETUPS = ("a0.5-T5", "a0.8-T6")
RUNS_HEADER = ("group,method,group_index,run_index,seed,touchdown,success,outcome,"
               "position_error_m,horizontal_velocity_error_mps,vertical_impact_velocity_mps,"
               "roll_error_deg,pitch_error_deg,yaw_error_deg,landing_duration_s,total_time_s,"
               "aborted_landings,touchdown_x_pad_m,touchdown_y_pad_m")


def write_comparison(cdir, runs=8, old_format=False):
    """A comparison campaign as `deckland campaign` writes it: groups "<setup>/<method>"."""
    import random

    rng = random.Random(17)
    os.makedirs(cdir, exist_ok=True)
    header = RUNS_HEADER.split(",")
    if old_format:
        header = header[:-2]
    lines = [",".join(header)]
    groups = []
    gi = 0
    for s in SETUPS:
        for mi, m in enumerate(METHODS):
            name = f"{s}/{m}"
            groups.append({"name": name, "method": m.replace("nofaa", "no-faa"), "runs": runs})
            for i in range(runs):
                fail = (i + mi) % 5 == 0
                touchdown = not (mi == 2 and i == runs - 1)
                if touchdown:
                    x, y = rng.gauss(0.1 * mi, 0.2), rng.gauss(0.0, 0.15)
                    vals = [math.hypot(x, y), abs(rng.gauss(0.3, 0.1)),
                            abs(rng.gauss(0.5 + 0.3 * mi, 0.15)), rng.gauss(0, 2 + mi),
                            rng.gauss(0, 2 + 2 * mi), rng.gauss(0, 3), rng.uniform(8, 20 + 5 * mi),
                            rng.uniform(30, 60), 0, x, y]
                else:
                    vals = [math.nan] * 7 + [90.0, 1, math.nan, math.nan]
                outcome = "success" if touchdown and not fail else (
                    "impact_too_fast" if touchdown else "time_limit")
                vals = vals[:len(header) - 8]
                fields = [name, groups[-1]["method"], gi, i, 1000 * gi + i,
                          int(touchdown), int(touchdown and not fail), outcome]
                fields += ["nan" if isinstance(v, float) and math.isnan(v) else repr(v)
                           for v in vals]
                lines.append(",".join(str(f) for f in fields))
            gi += 1
    with open(os.path.join(cdir, "runs.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")
    summary = {"schema": "deckland.campaign.v1", "campaign": "synthetic-comparison", "seed": 1,
               "runs": runs * len(groups), "wall_s": 0.0,
               "success_criteria": {"pad_length_m": 2.5, "pad_width_m": 1.7},
               "groups": groups}
    with open(os.path.join(cdir, "summary.json"), "w") as f:
        json.dump(summary, f)


def plot_comparison(args):
    need_matplotlib()
    cdir = os.path.join(args.work, "comparison")
    shutil.rmtree(cdir, ignore_errors=True)
    write_comparison(cdir)
    out = os.path.join(args.work, "figures-comparison")
    shutil.rmtree(out, ignore_errors=True)
    run([args.deckland, "plot", cdir, "--out", out])
    for name in COMPARISON_FIGURES:
        check_figure(os.path.join(out, name + ".png"))
    svg = os.path.join(args.work, "figures-comparison-svg")
    shutil.rmtree(svg, ignore_errors=True)
    run([args.deckland, "plot", cdir, "--out", svg, "--format", "svg"])
    for name in COMPARISON_FIGURES:
        check_figure(os.path.join(svg, name + ".svg"))
    # Without '/' in the group names it is not a comparison: no comparison figures.
    plain = os.path.join(args.work, "comparison-plain")
    shutil.rmtree(plain, ignore_errors=True)
    write_comparison(plain)
    with open(os.path.join(plain, "summary.json")) as f:
        summary = json.load(f)
    for g in summary["groups"]:
        g["name"] = g["name"].replace("/", "-")
    with open(os.path.join(plain, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(plain, "runs.csv")) as f:
        text = f.read()
    with open(os.path.join(plain, "runs.csv"), "w") as f:
        f.write(re.sub(r"^([^,\n]*)/", r"\1-", text, flags=re.M))
    out_plain = os.path.join(args.work, "figures-comparison-plain")
    shutil.rmtree(out_plain, ignore_errors=True)
    run([args.deckland, "plot", plain, "--out", out_plain])
    names = sorted(os.listdir(out_plain))
    check(not any(n.startswith("comparison_") for n in names),
          f"a campaign without '<setup>/<method>' groups has no comparison figure ({len(names)} "
          "figures)")
    # A runs.csv of an older deckland (no touchdown_x_pad_m, touchdown_y_pad_m): no
    # touchdown figures and a warning, the rest is drawn.
    old = os.path.join(args.work, "comparison-old")
    shutil.rmtree(old, ignore_errors=True)
    write_comparison(old, old_format=True)
    out_old = os.path.join(args.work, "figures-comparison-old")
    shutil.rmtree(out_old, ignore_errors=True)
    p = run([args.deckland, "plot", old, "--out", out_old])
    names = sorted(os.listdir(out_old))
    check("touchdown_x_pad_m" in p.stderr and
          not any(n.startswith("campaign_touchdowns_") for n in names) and
          "comparison_precision.png" in names,
          "an older runs.csv: a warning, no touchdown figure, the comparison figures")


# ----------------------------------------------------------------------------- replay


def chromium_binary():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def chromium(url, extra, timeout=180):
    exe = chromium_binary()
    profile = tempfile.mkdtemp(prefix="deckland-chromium-")
    try:
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
               "--no-first-run", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}",
               # WebGL on the CPU (SwiftShader) without --disable-gpu's deprecation warning.
               "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
               "--window-size=1280,720", "--hide-scrollbars"] + extra + [url]
        print("$ " + " ".join(cmd), flush=True)
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              timeout=timeout)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def replay(args):
    if chromium_binary() is None:
        raise Skip("Debian's chromium is not installed (scripts/deps installs it)")
    if not os.path.isfile(os.path.join(THREE_DIR, "three.min.js")):
        raise Skip(f"{THREE_DIR}/three.min.js is missing: Debian's libjs-three is not installed")
    run_dir = os.path.join(args.work, "run")
    page = os.path.join(args.work, "replay.html")
    run([args.deckland, "replay", run_dir, "--html", page])
    with open(page, encoding="utf-8") as f:
        html = f.read()
    check(re.search(r"<script[^>]*\bsrc\s*=", html) is None, "the page loads no script file")
    check(re.search(r"<link\b", html) is None, "the page links no file")
    check("default-src 'none'" in html, "the page forbids network requests (CSP)")
    check('REVISION="111"' in html, "Debian's three.js r111 is inlined")

    # A missing three.js is a clear error.
    p = run([args.deckland, "replay", run_dir, "--html", page + ".x", "--three-dir",
             os.path.join(args.work, "no-three")], check=False)
    check(p.returncode != 0 and "libjs-three" in p.stderr,
          "a missing three.js fails and names the package libjs-three")

    with open(os.path.join(run_dir, "run.json")) as f:
        run_json = json.load(f)
    url = "file://" + os.path.abspath(page) + "#selftest"
    p = chromium(url, ["--dump-dom"])
    m = re.search(r'<pre id="deckland-selftest">(.*?)</pre>', p.stdout, re.S)
    if m is None:
        print(p.stderr[-4000:], file=sys.stderr)
        raise Failure("the self-test did not write its result (the page's script did not run)")
    text = m.group(1).replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", '"')
    res = json.loads(text.replace("&amp;", "&"))
    print(json.dumps({k: v for k, v in res.items() if k != "metrics_text"}, indent=1))
    check(res["errors"] == [], f"no errors in the page: {res['errors']}")
    uncaught = [ln for ln in p.stderr.splitlines() if "CONSOLE" in ln and "Uncaught" in ln]
    check(not uncaught, f"no uncaught exception in the browser log: {uncaught}")
    for key in ("canvas_start", "canvas_end"):
        s = res[key]
        check(s["width"] >= 640 and s["height"] >= 360, f"{key}: canvas {s['width']} x {s['height']}")
        check(s["distinct_colors"] >= 16, f"{key}: {s['distinct_colors']} distinct colours")
        check(s["non_background_fraction"] > 0.1,
              f"{key}: {100 * s['non_background_fraction']:.1f} % of the canvas is not sky")
    for cam, s in res["cameras"].items():
        check(s["distinct_colors"] >= 16, f"camera {cam}: {s['distinct_colors']} distinct colours")
    check(abs(res["time_after_scrub"] - res["t_end"]) < 1e-6, "the scrubber reaches the end")
    t_contact = run_json.get("first_contact_time_s")
    if isinstance(t_contact, (int, float)) and t_contact > res["t_start"]:
        check(res["metrics_hidden_at_start"], "the touchdown metrics are hidden at the start")
    check(res["metrics_visible"], "the touchdown metrics are shown at the end")
    metrics = run_json["metrics"]
    text = res["metrics_text"]
    check("position error" in text and run_json["outcome"] in text,
          f"the metrics name the outcome ({run_json['outcome']}) and the position error")
    if isinstance(metrics.get("position_error_m"), (int, float)):
        shown = f"{metrics['position_error_m']:.3f} m"
        check(shown in text, f"the page shows the run's position error {shown}")
    hor = res["horizon"]
    check(hor["in_scene"], "the planned-horizon line object is in the scene")
    check(res["plans"] > 0, f"the page holds {res['plans']} plans of plan.csv")
    check(res["horizon_points"] == 20, f"the planned horizon shows {res['horizon_points']} points")
    check(hor["plan_t"] is not None and 0 <= res["horizon_t_mid"] - hor["plan_t"] <= 0.1,
          f"the horizon is the last plan before t = {res['horizon_t_mid']:.2f} s "
          f"(planned at {hor['plan_t']})")
    gap = math.dist(hor["first"], res["uav_at_mid"])
    check(gap < 1.0, f"the horizon starts at the UAV ({gap:.2f} m away)")
    check(res["horizon_plans_seen"] >= 3,
          f"scrubbing over 0.4 s shows {res['horizon_plans_seen']} different plans")
    corr = res["wave_deck_correlation"]
    check(corr is not None and corr > 0.5,
          f"the boat's recorded heave follows the page's sea at the pad (correlation {corr})")

    # A screenshot at touchdown, as a user would see it.
    shot = os.path.join(args.work, "replay_touchdown.png")
    if os.path.exists(shot):
        os.remove(shot)
    url = "file://" + os.path.abspath(page) + "#t=touchdown&cam=deck"
    chromium(url, [f"--screenshot={shot}", "--virtual-time-budget=3000"])
    check(os.path.isfile(shot) and os.path.getsize(shot) > 20000,
          f"the screenshot at touchdown was written ({os.path.getsize(shot) if os.path.exists(shot) else 0} bytes)")
    try:
        need_matplotlib()
    except Skip:
        return
    w, h, ink, colors = image_stats(shot)
    check(colors >= 32 and ink > 0.1,
          f"the screenshot is not blank ({colors} colours, {100 * ink:.0f} % off the main colour)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=("fixture", "plot-run", "plot-campaign", "plot-comparison",
                                     "replay"))
    ap.add_argument("--deckland", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    try:
        {"fixture": fixture, "plot-run": plot_run, "plot-campaign": plot_campaign,
         "plot-comparison": plot_comparison, "replay": replay}[args.what](args)
    except Skip as e:
        print(f"SKIP: {e}")
        return SKIP
    except Failure as e:
        print(f"FAIL: {e}", file=sys.stderr)
        return 1
    except subprocess.TimeoutExpired as e:
        print(f"FAIL: timed out: {e}", file=sys.stderr)
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
