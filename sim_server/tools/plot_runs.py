#!/usr/bin/python3
"""Plots of pilcfd-sim run folders: positions, attitudes, controls, thrust and
power against time. Several run folders are overlaid (one colour each), so a
scenario flown with different coupling modes or settings compares directly.

usage: plot_runs.py --out DIR RUN_DIR [RUN_DIR ...]
Writes DIR/positions.png, attitudes.png, controls.png, thrust.png.
Needs Debian's python3-matplotlib and python3-numpy (/usr/bin/python3).
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

M_TO_FT = 1.0 / 0.3048


def load(run_dir):
    path = os.path.join(run_dir, "timeseries.csv")
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    label = os.path.basename(os.path.normpath(run_dir))
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            label = json.load(f)["scenario"]["name"]
    except (OSError, KeyError, ValueError):
        pass
    return label, data


def figure(runs, panels, title, path):
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.3 * len(panels)), sharex=True)
    for ax, (ylabel, series) in zip(np.atleast_1d(axes), panels):
        for i, (label, d) in enumerate(runs):
            colour = "C%d" % i
            for j, (column, scale, style, suffix) in enumerate(series):
                ax.plot(d["t_s"], d[column] * scale, style, color=colour, lw=1.2 if style == "-" else 0.9,
                        label=label + suffix if j == 0 or suffix else None)
        ax.set_ylabel(ylabel)
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.grid(True, alpha=0.3)
    np.atleast_1d(axes)[0].legend(loc="best", fontsize=8)
    np.atleast_1d(axes)[-1].set_xlabel("time, s")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("runs", nargs="+")
    a = p.parse_args()
    runs = [load(r) for r in a.runs]
    names = [label for label, _ in runs]
    # The same scenario flown twice (another pace or setting): name the folder too.
    runs = [(label + " (" + os.path.basename(os.path.normpath(d)) + ")" if names.count(label) > 1 else label, data)
            for (label, data), d in zip(runs, a.runs)]
    os.makedirs(a.out, exist_ok=True)
    figure(runs, [
        ("north, ft", [("north_m", M_TO_FT, "-", ""), ("ref_north_m", M_TO_FT, "--", " reference")]),
        ("east, ft", [("east_m", M_TO_FT, "-", ""), ("ref_east_m", M_TO_FT, "--", " reference")]),
        ("height, ft", [("down_m", -M_TO_FT, "-", ""), ("ref_down_m", -M_TO_FT, "--", " reference")]),
        ("position error, ft", [("position_error_ft", 1.0, "-", "")]),
    ], "Position (NED from the scenario origin)", os.path.join(a.out, "positions.png"))
    figure(runs, [
        ("roll, deg", [("roll_deg", 1.0, "-", "")]),
        ("pitch, deg", [("pitch_deg", 1.0, "-", "")]),
        ("yaw, deg", [("yaw_deg", 1.0, "-", "")]),
    ], "Attitude", os.path.join(a.out, "attitudes.png"))
    figure(runs, [
        ("lateral, %", [("lateral_pct", 1.0, "-", "")]),
        ("longitudinal, %", [("longitudinal_pct", 1.0, "-", "")]),
        ("collective, %", [("collective_pct", 1.0, "-", "")]),
        ("pedal, %", [("pedal_pct", 1.0, "-", "")]),
    ], "Controls", os.path.join(a.out, "controls.png"))
    figure(runs, [
        ("main rotor thrust, lbf", [("main_rotor_thrust_N", 1.0 / 4.4482216152605, "-", "")]),
        ("main rotor power, hp", [("main_rotor_power_W", 1.0 / 745.69987158227, "-", "")]),
        ("rotor speed, rad/s", [("rotor_speed_radps", 1.0, "-", "")]),
    ], "Main rotor", os.path.join(a.out, "thrust.png"))
    print("plots: " + ", ".join(os.path.join(a.out, n) for n in
                                ("positions.png", "attitudes.png", "controls.png", "thrust.png")))


if __name__ == "__main__":
    main()
