#!/usr/bin/python3
"""The figures of deploy/lab/fault-bench.sh, one block per fault, from its
folder: the sim's summary.json and timeseries.csv, the monitor's
monitor.json, the processes' stamped logs and the bench's events.log (wall
clock of the flight's start, each injection and restore). Times "after" an
injection are the bench's clock (log lines stamped as they arrived). Also
checks that each run folder is complete and readable: summary.json parses
and has `faults`, every timeseries row is whole and the flight reached its
end (or says where it stopped), the CFD's checkpoint manifest names a set
whose rank files are all there. Writes OUT/figures.json; prints a table.

    fault_figures.py OUT FAULT...
"""
import csv
import json
import os
import sys


def stamped(path):
    out = []
    if not os.path.exists(path):
        return out
    with open(path, errors="replace") as f:
        for line in f:
            t, _, rest = line.rstrip("\n").partition(" ")
            try:
                out.append((float(t), rest))
            except ValueError:
                pass
    return out


def events(path):
    ev = {}
    for t, what in stamped(path):
        ev.setdefault(what.split(" ")[0], t)
    return ev


def first_after(lines, t0, *needles):
    for t, l in lines:
        if t >= t0 and any(n in l for n in needles):
            return t, l
    return None, None


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def timeseries(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError:
        return None
    return rows


def checkpoint_ok(cfd):
    d = os.path.join(cfd, "checkpoint")
    m = os.path.join(d, "manifest")
    if not os.path.exists(m):
        return "no checkpoint"
    kv = {}
    with open(m) as f:
        for line in f:
            k, _, v = line.strip().partition(" ")
            kv[k] = v
    step, ranks = kv.get("step"), int(kv.get("ranks", "0"))
    missing = [r for r in range(ranks) if not os.path.exists(os.path.join(d, "rank%d.step%s.bin" % (r, step)))]
    stray = [n for n in os.listdir(d) if n.endswith(".tmp") or ".tmp." in n]
    if missing:
        return "manifest names step %s but rank files %s are missing" % (step, missing)
    return "step %s, %d rank files%s" % (step, ranks, ", temporaries left: %s" % stray if stray else "")


def pct(j, key, q):
    try:
        v = j[key][q]
        return None if v is None else round(float(v), 2)
    except (KeyError, TypeError):
        return None


def figures(out, fault, flight_s):
    d = os.path.join(out, fault)
    ev = events(os.path.join(d, "events.log"))
    sim = stamped(os.path.join(d, "sim.log"))
    cfd = stamped(os.path.join(d, "cfd.log"))
    s = load_json(os.path.join(d, "run", "summary.json"))
    mon = load_json(os.path.join(d, "monitor.json"))
    rows = timeseries(os.path.join(d, "run", "timeseries.csv"))
    if rows is None:
        rows = timeseries(os.path.join(d, "run", "timeseries.csv.partial"))
    r = {"fault": fault}
    # The run folder.
    folder = {"summary_json": s is not None and "faults" in s}
    if rows:
        header, body = rows[0], rows[1:]
        whole = all(len(x) == len(header) for x in body)
        folder["timeseries_rows"] = len(body)
        folder["timeseries_whole_rows"] = whole
        folder["reached_t_s"] = float(body[-1][0]) if body else None
        ci = header.index("cfd_staleness_s")
        si = header.index("inflow_source")
        hi = header.index("inceptor_hold")
        on = [float(x[ci]) for x in body if x[si] == "cfd"]
        r["mean_staleness_on_cfd_s"] = round(sum(on) / len(on), 3) if on else None
        held = [float(x[0]) for x in body if x[hi] == "1"]
        r["inceptor_hold_rows"] = len(held)
    folder["checkpoint"] = checkpoint_ok(os.path.join(d, "cfd"))
    folder["cfd_bridge_json"] = os.path.exists(os.path.join(d, "cfd", "cfd_bridge.json"))
    r["run_folder"] = folder
    if s:
        for k in ("real_time_factor", "deadline_misses", "exchanges", "answered_exchanges", "unanswered_exchanges",
                  "rejected_replies", "degraded_replies", "cfd_fallbacks", "cfd_lost", "max_cfd_staleness_s",
                  "free_flight_fraction_on_cfd", "flow_samples_lost", "passed"):
            v = s.get(k)
            r[k] = round(v, 3) if isinstance(v, float) else v
        r["faults"] = s.get("faults")
    if mon:
        r["pilot_latency_ms"] = {q: pct(mon, "pilot_latency_ms", q) for q in ("p50", "p99", "max")}
        r["exchange_round_trip_ms"] = {q: pct(mon, "exchange_round_trip_ms", q) for q in ("p50", "p99", "max")}
        r["sequence_gaps_by_topic"] = mon.get("sequence_gaps_by_topic")
    stats = load_json(os.path.join(d, "linkem-bridge.stats"))
    if stats:
        r["bridge_link_frames"] = {k: v for k, v in stats.items() if k != "settings"}
    # Detection and reaction times on the bench's clock.
    t_inj = ev.get("inject")
    if t_inj is not None:
        t, l = first_after(sim, t_inj, "own inflow", "CFD lost")
        r["sim_fell_back_after_s"] = round(t - t_inj, 3) if t else None
        t, l = first_after(cfd, t_inj, "CFD lost", "noticed that process rank")
        r["cfd_side_reported_after_s"] = round(t - t_inj, 3) if t else None
        t, l = first_after(sim, t_inj, "no fresh PilotInput")
        r["inceptor_hold_after_s"] = round(t - t_inj, 3) if t else None
    t_res = ev.get("restore")
    if t_res is not None:
        t, l = first_after(sim, t_res, "rotor on CFD inflow")
        r["coupling_resumed_after_restore_s"] = round(t - t_res, 3) if t else None
    # Sim time against the bench's clock: realtime pacing flies sim time s
    # at wall time >= flight start + s (it never runs ahead; it lags only
    # by overruns it has not caught up, ~0.03 s over these flights).
    t_fl = ev.get("flight")
    if rows and t_fl is not None and t_inj is not None:
        cut_s = t_inj - t_fl
        r["inject_sim_time_s"] = round(cut_s, 3)
        r["rows_on_cfd_in_the_second_before"] = sum(1 for x in body if cut_s - 1.0 <= float(x[0]) < cut_s and x[si] == "cfd")
        if t_res is not None:
            lo, hi = cut_s + 1.5, t_res - t_fl - 0.2  # flown at least 1.5 s after the cut, before the restore
            r["rows_on_cfd_while_cut"] = sum(1 for x in body if lo <= float(x[0]) <= hi and x[si] == "cfd")
            r["rows_while_cut"] = sum(1 for x in body if lo <= float(x[0]) <= hi)
            res_s = t_res - t_fl
            on_after = [float(x[0]) for x in body if float(x[0]) >= res_s and x[si] == "cfd"]
            r["first_cfd_row_after_restore_sim_s"] = round(on_after[0] - res_s, 3) if on_after else None
    return r


def main():
    out, faults = sys.argv[1], sys.argv[2:]
    flight_s = 15.0
    all_r = [figures(out, f, flight_s) for f in faults]
    with open(os.path.join(out, "figures.json"), "w") as f:
        json.dump(all_r, f, indent=1)
    cols = [("fault", "fault"), ("rtf", "real_time_factor"), ("misses", "deadline_misses"),
            ("on_cfd", "free_flight_fraction_on_cfd"), ("fallbk", "cfd_fallbacks"), ("stale_max", "max_cfd_staleness_s"),
            ("stale_mean", "mean_staleness_on_cfd_s"), ("unans", "unanswered_exchanges"), ("lost", "flow_samples_lost")]
    print(" ".join("%-10s" % c for c, _ in cols) + " pilot p50/p99 ms   exchange RT p50/p99/max ms")
    for r in all_r:
        pl, rt = r.get("pilot_latency_ms") or {}, r.get("exchange_round_trip_ms") or {}
        print(" ".join("%-10s" % (r.get(k),) for _, k in cols) + "  %s/%s   %s/%s/%s" % (
            pl.get("p50"), pl.get("p99"), rt.get("p50"), rt.get("p99"), rt.get("max")))
    for r in all_r:
        print("%s: gaps %s; fell back after %s s; CFD side reported after %s s; hold after %s s; resumed after restore %s s"
              % (r["fault"], r.get("sequence_gaps_by_topic"), r.get("sim_fell_back_after_s"),
                 r.get("cfd_side_reported_after_s"), r.get("inceptor_hold_after_s"),
                 r.get("coupling_resumed_after_restore_s")))
        print("    faults: %s" % json.dumps(r.get("faults")))
        print("    run folder: %s; link frames: %s" % (json.dumps(r["run_folder"]), json.dumps(r.get("bridge_link_frames"))))


if __name__ == "__main__":
    main()
