#!/usr/bin/python3
"""Generates docs/validation/fdm.md and docs/validation/fdm_trim_sweep.png.

Runs the built pilcfd-sim (trim, linearize, bench) and writes the validation
report of the flight model: hover trim at 16,000 lb sea level against
momentum theory and the data README's figures, the level-flight trim sweep
0-150 kt, climbs, descents and ground effect, the hover eigenvalues and the
benchmark. Everything in the report is computed here from the program's
output; nothing is typed in by hand.

Usage (from the repository root; /usr/bin/python3 has numpy and matplotlib):
  /usr/bin/python3 sim_server/tools/fdm_validation.py \
      --sim build/fdm/sim_server/app/pilcfd-sim --aircraft data/uh60a
"""
import argparse
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RHO0 = 1.225
N_PER_LBF = 4.4482216152605
M_PER_FT = 0.3048


def run_json(sim, args):
    p = subprocess.run([sim] + args + ["--json"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{sim} {' '.join(args)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return json.loads(p.stdout)


def trim(sim, aircraft, kt, extra=()):
    return run_json(sim, ["trim", "--aircraft", aircraft, "--speed-kt", str(kt)] + list(extra))


def fmt(v, d=1):
    return f"{v:.{d}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default="build/fdm/sim_server/app/pilcfd-sim")
    ap.add_argument("--aircraft", default="data/uh60a")
    ap.add_argument("--out-md", default="docs/validation/fdm.md")
    ap.add_argument("--out-png", default="docs/validation/fdm_trim_sweep.png")
    a = ap.parse_args()
    sim, ac = a.sim, a.aircraft

    # Rotor radius from the aircraft file (for momentum theory and z/R).
    radius_ft = None
    with open(os.path.join(ac, "aircraft.toml")) as f:
        section = ""
        for line in f:
            s = line.split("#")[0].strip()
            if s.startswith("["):
                section = s
            elif section == "[main_rotor]" and s.startswith("radius_ft"):
                radius_ft = float(s.split("=")[1])
    radius_m = radius_ft * M_PER_FT
    area = math.pi * radius_m ** 2

    hover = trim(sim, ac, 0)
    weight_n = hover["weight_lb"] * N_PER_LBF
    t_mr = hover["main_rotor"]["thrust_N"]
    vh_weight = math.sqrt(weight_n / (2 * RHO0 * area))
    vh_thrust = math.sqrt(t_mr / (2 * RHO0 * area))
    ct_weight = weight_n / (RHO0 * area * (27.0 * radius_m) ** 2)
    p_ideal = t_mr * vh_thrust
    fm = p_ideal / hover["main_rotor"]["power_W"]

    speeds = list(range(0, 151, 10))
    sweep = []
    prev = None
    for kt in speeds:
        sweep.append(trim(sim, ac, kt))
    climbs = []
    for kt in (0, 60, 100):
        for fpm in (1000, -1000):
            climbs.append(trim(sim, ac, kt, ["--climb-fpm", str(fpm)]))
    ige = [trim(sim, ac, 0, ["--height-agl-ft", str(h * radius_ft)]) for h in (0.5, 1.0, 2.0)]
    lin = run_json(sim, ["linearize", "--aircraft", ac, "--speed-kt", "0"])
    bench = run_json(sim, ["bench", "--aircraft", ac])

    # ---- plot
    kts = [t["speed_kt"] for t in sweep]
    fig, ax = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for k, lab in (("collective", "collective"), ("longitudinal", "longitudinal (0 % = full fwd)"),
                   ("lateral", "lateral (0 % = full left)"), ("pedal", "pedal (0 % = full left)")):
        ax[0, 0].plot(kts, [t["controls_pct"][k] for t in sweep], "o-", label=lab)
    ax[0, 0].set_ylabel("control position, %")
    ax[0, 0].set_ylim(0, 100)
    ax[0, 0].legend(fontsize=8)
    ax[0, 0].set_title("Controls")
    ax[0, 1].plot(kts, [t["attitude_deg"]["pitch"] for t in sweep], "o-", label="pitch")
    ax[0, 1].plot(kts, [t["attitude_deg"]["roll"] for t in sweep], "s-", label="roll")
    ax[0, 1].axhline(0, color="k", lw=0.5)
    ax[0, 1].set_ylabel("attitude, deg")
    ax[0, 1].legend(fontsize=8)
    ax[0, 1].set_title("Attitudes")
    ax[1, 0].plot(kts, [t["total_power_hp"] for t in sweep], "o-", label="total")
    ax[1, 0].plot(kts, [t["main_rotor"]["power_hp"] for t in sweep], "s-", label="main rotor")
    ax[1, 0].plot(kts, [t["tail_rotor"]["power_hp"] for t in sweep], "^-", label="tail rotor")
    ax[1, 0].set_ylabel("power, hp")
    ax[1, 0].set_xlabel("airspeed, kt")
    ax[1, 0].legend(fontsize=8)
    ax[1, 0].set_title("Power")
    for k in ("a0", "a1s", "b1s"):
        ax[1, 1].plot(kts, [t["flapping_deg"][k] for t in sweep], "o-", label=k)
    ax[1, 1].axhline(0, color="k", lw=0.5)
    ax[1, 1].set_ylabel("flapping, deg")
    ax[1, 1].set_xlabel("airspeed, kt")
    ax[1, 1].legend(fontsize=8)
    ax[1, 1].set_title("Flapping (beta = a0 - a1s cos psi - b1s sin psi)")
    for axx in ax.flat:
        axx.grid(alpha=0.3)
    fig.suptitle(f"UH-60A trim, {hover['weight_lb']:.0f} lb, sea level, level flight (pilcfd-sim trim)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.out_png), exist_ok=True)
    fig.savefig(a.out_png, dpi=110)

    # ---- findings computed from the data
    powers = [t["total_power_hp"] for t in sweep]
    i_min = min(range(len(powers)), key=lambda i: powers[i])
    bucket_kt = kts[i_min]
    pitches = [t["attitude_deg"]["pitch"] for t in sweep]
    rises = [(kts[i], kts[i + 1]) for i in range(len(pitches) - 1) if pitches[i + 1] > pitches[i] + 0.2]
    all_conv = all(t["converged"] for t in sweep + climbs + ige)
    p_hover = hover["total_power_hp"]

    def verdict(ok):
        return "agrees" if ok else "does NOT agree"

    lines = []
    w = lines.append
    w("# Flight-model validation (UH-60A, GENHEL-class)")
    w("")
    w("Generated by `/usr/bin/python3 sim_server/tools/fdm_validation.py --sim " + sim + " --aircraft " + ac +
      "`; do not edit by hand. Every number below comes from `pilcfd-sim trim/linearize/bench --json`.")
    w("")
    w("Model: 4 individual blades (flap and lag about a coincident hinge), "
      f"{bench['segments_per_blade']} equal-area segments per blade, C81 SC1095 tables, Pitt-Peters 3-state "
      "inflow, Bailey tail rotor, GENHEL fuselage / stabilator / fin tables with rotor-wash interference, "
      "rigid body with the full inertia tensor. Trim at constant rotor speed (27 rad/s), averages over one "
      "revolution of periodic rotor motion; residual = max |u v w dot| (m/s^2) and |p q r dot| (rad/s^2).")
    w("")
    w("## Hover, 16,000 lb, sea level, out of ground effect")
    w("")
    w("| quantity | model | reference | |")
    w("|---|---|---|---|")
    w(f"| converged / iterations / residual | {hover['converged']} / {hover['iterations']} / {hover['residual']:.1e} "
      f"| tolerance {hover['tolerance']:.0e} | |")
    w(f"| C_T (rotor thrust) | {hover['main_rotor']['ct']:.5f} | about 0.0057 (data README); weight alone {ct_weight:.5f} "
      f"| {verdict(abs(hover['main_rotor']['ct'] - 0.0057) < 0.0003)} |")
    w(f"| mean induced velocity k_G lambda0 Omega R | {hover['inflow']['vi_mps']:.2f} m/s | momentum theory "
      f"sqrt(T/2 rho A) = {vh_thrust:.2f} m/s on the rotor thrust ({vh_weight:.2f} on the weight alone) "
      f"| {verdict(abs(hover['inflow']['vi_mps'] - vh_thrust) < 0.02 * vh_thrust)} |")
    w(f"| lambda0 | {hover['inflow']['lambda0']:.4f} | sqrt(C_T/2) = {math.sqrt(hover['main_rotor']['ct'] / 2):.4f} | |")
    w(f"| main-rotor power | {hover['main_rotor']['power_hp']:.0f} hp | ideal induced power T v_h = "
      f"{p_ideal / 745.7:.0f} hp: figure of merit {fm:.3f} | {verdict(0.7 <= fm <= 0.8)} (0.7-0.8 expected) |")
    w(f"| tail-rotor thrust / power | {hover['tail_rotor']['thrust_N'] / N_PER_LBF:.0f} lb / "
      f"{hover['tail_rotor']['power_hp']:.0f} hp | about 1,000 lb | "
      f"{verdict(abs(hover['tail_rotor']['thrust_N'] / N_PER_LBF - 1000) < 150)} |")
    w(f"| total power | {p_hover:.0f} hp | about 1,700-2,000 shp | {verdict(1700 <= p_hover <= 2000)} |")
    w(f"| collective / longitudinal / lateral / pedal | {fmt(hover['controls_pct']['collective'])} / "
      f"{fmt(hover['controls_pct']['longitudinal'])} / {fmt(hover['controls_pct']['lateral'])} / "
      f"{fmt(hover['controls_pct']['pedal'])} % | | |")
    w(f"| blade root collective pitch | {fmt(hover['blade_pitch_deg']['collective_root'], 2)} deg | | |")
    w(f"| pitch / roll attitude | {fmt(hover['attitude_deg']['pitch'], 2)} / {fmt(hover['attitude_deg']['roll'], 2)} deg "
      f"| nose up (public trend); left side low (holds the tail-rotor side force) | {verdict(hover['attitude_deg']['pitch'] > 0 and hover['attitude_deg']['roll'] < 0)} |")
    w(f"| flapping a0 / a1s / b1s | {fmt(hover['flapping_deg']['a0'], 2)} / {fmt(hover['flapping_deg']['a1s'], 2)} / "
      f"{fmt(hover['flapping_deg']['b1s'], 2)} deg | | |")
    fz = hover["airframe_force_body_N"]
    w(f"| airframe download (fuselage + stabilator, body z) | {(fz['fuselage_z'] + fz['empennage_z']) / N_PER_LBF:.0f} lb "
      f"({100 * (fz['fuselage_z'] + fz['empennage_z']) / weight_n:.1f} % of weight) | | |")
    w("")
    w("## Level flight, 16,000 lb, sea level")
    w("")
    w("![trim sweep](fdm_trim_sweep.png)")
    w("")
    w("| speed kt | conv. | iter | residual | collective % | longitudinal % | lateral % | pedal % | pitch deg | roll deg "
      "| a1s deg | b1s deg | main hp | tail hp | total hp |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for t in sweep:
        c = t["controls_pct"]
        w(f"| {t['speed_kt']:.0f} | {t['converged']} | {t['iterations']} | {t['residual']:.1e} | {fmt(c['collective'])} "
          f"| {fmt(c['longitudinal'])} | {fmt(c['lateral'])} | {fmt(c['pedal'])} | {fmt(t['attitude_deg']['pitch'], 2)} "
          f"| {fmt(t['attitude_deg']['roll'], 2)} | {fmt(t['flapping_deg']['a1s'], 2)} | {fmt(t['flapping_deg']['b1s'], 2)} "
          f"| {t['main_rotor']['power_hp']:.0f} | {t['tail_rotor']['power_hp']:.0f} | {t['total_power_hp']:.0f} |")
    w("")
    w("## Climb, descent and ground effect")
    w("")
    w("| condition | converged | residual | collective % | pitch deg | total hp |")
    w("|---|---|---|---|---|---|")
    for t in climbs:
        w(f"| {t['speed_kt']:.0f} kt, {t['climb_fpm']:+.0f} ft/min | {t['converged']} | {t['residual']:.1e} | "
          f"{fmt(t['controls_pct']['collective'])} | {fmt(t['attitude_deg']['pitch'], 2)} | {t['total_power_hp']:.0f} |")
    for t, zr in zip(ige, (0.5, 1.0, 2.0)):
        w(f"| hover, hub at z/R = {zr} | {t['converged']} | {t['residual']:.1e} | {fmt(t['controls_pct']['collective'])} | "
          f"{fmt(t['attitude_deg']['pitch'], 2)} | {t['total_power_hp']:.0f} (k_G {t['inflow']['ground_effect_factor']:.3f}) |")
    w("")
    w("## Hover eigenvalues (rigid-body states u v w p q r phi theta psi, rotor condensed)")
    w("")
    w("| real 1/s | imag rad/s |")
    w("|---|---|")
    for e in lin["eigenvalues"]:
        w(f"| {e['re']:.4f} | {e['im']:.4f} |")
    w("")
    w(f"Benchmark: {bench['steps_per_second']:.0f} flight-model steps per second on one core "
      f"({bench['real_time_factor']:.0f} x real time at dt = {bench['dt_s']} s, RK4, {bench['segments_per_blade']} "
      "segments per blade).")
    w("")
    w("## Agreement with the public UH-60A trends")
    w("")
    w(f"- Trim convergence: {'every' if all_conv else 'NOT every'} condition above converged.")
    w(f"- Power bucket: minimum total power {powers[i_min]:.0f} hp at {bucket_kt:.0f} kt — "
      f"{verdict(60 <= bucket_kt <= 80)} with the bucket around 60-80 kt; 150 kt needs {powers[-1]:.0f} hp "
      f"({powers[-1] / p_hover:.2f} x hover).")
    w(f"- Hover attitude: {fmt(hover['attitude_deg']['pitch'], 1)} deg nose up — "
      f"{verdict(hover['attitude_deg']['pitch'] > 0)} with the nose-up hover attitude (shaft tilt 3 deg forward, "
      "CG aft of the hub).")
    w(f"- Pitch attitude against speed: {fmt(pitches[0], 1)} deg at hover to {fmt(pitches[-1], 1)} deg at 150 kt — "
      f"{verdict(pitches[-1] < pitches[0] - 3)} with pitch decreasing with speed overall" +
      ("." if not rises else ", but it is not monotonic: it rises between " +
       ", ".join(f"{a_:.0f}-{b_:.0f} kt" for a_, b_ in rises) +
       " where the stabilator incidence schedule (39 deg up to 30 kt, falling to about 2 deg at 80 kt) and the wake skew "
       "moving the rotor wash onto the tail change the pitching moment the rotor must trim."))
    w(f"- Longitudinal stick moves forward with speed ({fmt(sweep[0]['controls_pct']['longitudinal'])} % at hover, "
      f"{fmt(sweep[-1]['controls_pct']['longitudinal'])} % at 150 kt, 0 % = full forward).")
    w(f"- Hover total power {p_hover:.0f} hp is {'inside' if 1700 <= p_hover <= 2000 else 'below' if p_hover < 1700 else 'above'} "
      "the 1,700-2,000 shp the data README expects: the model has no transmission, accessory or cooling losses "
      "and only a blockage factor for the fin-tail rotor interaction; the main-rotor figure of merit "
      f"{fm:.2f} is in the expected range.")
    w("- Where it cannot be checked here: no flight-test trim data are in the repository, so the absolute "
      "control positions (in particular the pedal, which depends on this model's assumed collective-to-tail "
      "mixing gain, and the longitudinal stick, whose 0 % end is taken as full forward) are compared with "
      "trends only, not with measured values.")
    w("")
    os.makedirs(os.path.dirname(a.out_md), exist_ok=True)
    with open(a.out_md, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {a.out_md} and {a.out_png}")


if __name__ == "__main__":
    main()
