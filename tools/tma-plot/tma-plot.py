#!/usr/bin/python3
"""tma-plot: the first graphical TMA aid (the thesis' future work). Reads the sensors file of
a run (keel batch --sensors-out FILE: every tracker with its kept observations, and the
target motion analysis solution) and draws, for one tracker:
  left:  bearing against time (sonar bearings, periscope marks), and the bearing the
         solution predicts over the same time;
  right: the plan: the own ship's track, bearing lines, periscope marks at their stadimeter
         ranges, and the solution's track (its course and speed through its position at
         its time, drawn over the observation span) with its 1-sigma range at the end.
Usage: tma-plot.py SENSORS.json [--tracker N] [--out tma.png]
Matplotlib from Debian (python3-matplotlib), Agg backend: no display needed."""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sensors", help="keel batch --sensors-out FILE")
    ap.add_argument("--tracker", type=int, default=0, help="tracker number (default: the solution's, else 1)")
    ap.add_argument("--out", default="tma.png", help="PNG to write")
    a = ap.parse_args()
    try:
        with open(a.sensors) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        print(f"tma-plot: {a.sensors}: {e}", file=sys.stderr)
        return 3
    sol = s.get("solution", {})
    n = a.tracker or sol.get("tracker") or 1
    tr = next((t for t in s.get("trackers", []) if t.get("number") == n), None)
    if tr is None or not tr.get("history"):
        print(f"tma-plot: {a.sensors}: no tracker {n} with observations", file=sys.stderr)
        return 3
    cols = tr["history_columns"]
    rows = [dict(zip(cols, r)) for r in tr["history"]]
    t = [r["t_s"] / 60 for r in rows]
    sonar = [r for r in rows if r["source"] == "sonar"]
    marks = [r for r in rows if r["source"] == "periscope"]

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 6))
    ax1.plot([r["bearing_deg"] for r in sonar], [r["t_s"] / 60 for r in sonar], ".", ms=2, label="sonar bearings")
    if marks:
        ax1.plot([r["bearing_deg"] for r in marks], [r["t_s"] / 60 for r in marks], "r^", label="periscope marks")
    have_sol = sol.get("valid") and sol.get("tracker") == n
    if have_sol:
        c, v = math.radians(sol["course_deg"]), sol["speed_kn"] * 1852 / 3600
        vn, ve = v * math.cos(c), v * math.sin(c)
        pred = []
        for r in rows:
            dt = r["t_s"] - sol["t_s"]
            pn, pe = sol["north_m"] + vn * dt, sol["east_m"] + ve * dt
            pred.append(math.degrees(math.atan2(pe - r["own_east_m"], pn - r["own_north_m"])) % 360)
        ax1.plot(pred, t, "k-", lw=1, label="solution's bearing")
    ax1.set_xlabel("true bearing (deg)")
    ax1.set_ylabel("time (min)")
    ax1.invert_yaxis()
    ax1.set_title(f"tracker {n} ({tr['contact']}): bearings against time")
    ax1.grid(True, alpha=0.3)
    ax1.legend(loc="best", fontsize=8)

    own_e = [r["own_east_m"] / 1000 for r in rows]
    own_n = [r["own_north_m"] / 1000 for r in rows]
    ax2.plot(own_e, own_n, "b-", label="own ship")
    reach = max(sol.get("range_m", 10000) * 1.3 if have_sol else 10000, 2000) / 1000
    step = max(1, len(rows) // 40)
    for r in rows[::step]:
        b = math.radians(r["bearing_deg"])
        x0, y0 = r["own_east_m"] / 1000, r["own_north_m"] / 1000
        ax2.plot([x0, x0 + reach * math.sin(b)], [y0, y0 + reach * math.cos(b)], color="0.7", lw=0.5)
    for r in marks:
        if r["range_m"] is not None:
            b = math.radians(r["bearing_deg"])
            ax2.plot(r["own_east_m"] / 1000 + r["range_m"] / 1000 * math.sin(b),
                     r["own_north_m"] / 1000 + r["range_m"] / 1000 * math.cos(b), "r^")
    if have_sol:
        t0, t1 = rows[0]["t_s"] - sol["t_s"], 0.0
        xs = [(sol["east_m"] + ve * dt) / 1000 for dt in (t0, t1)]
        ys = [(sol["north_m"] + vn * dt) / 1000 for dt in (t0, t1)]
        ax2.plot(xs, ys, "k-", lw=2, label=f"solution: {sol['course_deg']:05.1f} deg {sol['speed_kn']:.1f} kn")
        ax2.plot(xs[-1], ys[-1], "ko")
        ax2.add_patch(plt.Circle((xs[-1], ys[-1]), sol["range_sigma_m"] / 1000, fill=False, ls="--"))
        ax2.set_title(f"plan: range {sol['range_m'] / 1000:.2f} +- {sol['range_sigma_m'] / 1000:.2f} km"
                      f"{' (converged)' if sol.get('converged') else ''}")
    else:
        ax2.set_title("plan (no solution for this tracker)")
    ax2.set_xlabel("east (km)")
    ax2.set_ylabel("north (km)")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    print(f"tma-plot: wrote {a.out} (tracker {n}, {len(rows)} observations)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
