#!/usr/bin/env bash
# Monitor CPU benchmark (bench, not CI): the CPU time pilcfd-monitor spends
# (getrusage of the whole process: its loop, Cyclone's receive threads, the
# HTTP thread) while pilcfd-monitor-load publishes a full topology at real
# rates: AircraftState 100 Hz, PilotInput 50 Hz, Telemetry 2 x 2 Hz, and
# RotorSources (10,080 source + 485 query points, about 127 kB) and
# FlowSamples (485 velocities) at 50 Hz. Three cases, one after the other:
#   states      no RotorSources / FlowSamples
#   exchange    with them
#   dashboard   with them, and a client polling /api/summary, /api/series
#               and /metrics once a second (a browser on the dashboard)
# Prints each case's CPU seconds, wall seconds and CPU fraction, and a JSON
# line; run it as `cpulock exclusive bash bench/monitor_bench.sh` for figures.
#
#   bash bench/monitor_bench.sh [--duration-s T] [--points N] [--build DIR] [--work DIR]
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DURATION=30
POINTS=10080
BUILD="build/release"
WORK="build/bench/monitor"
die() { echo "monitor_bench.sh: error: $*" >&2; exit 1; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration-s) DURATION="${2:?}"; shift 2 ;;
    --points) POINTS="${2:?}"; shift 2 ;;
    --build) BUILD="${2:?}"; shift 2 ;;
    --work) WORK="${2:?}"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
cd "$REPO"
MONITOR="$BUILD/monitor/pilcfd-monitor"
LOAD="$BUILD/monitor/pilcfd-monitor-load"
[[ -x "$MONITOR" && -x "$LOAD" ]] || die "$MONITOR or $LOAD not found: build first (cmake --build --preset release)"
[[ "$DURATION" =~ ^[0-9]+$ && "$DURATION" -ge 5 ]] || die "--duration-s must be an integer >= 5"
mkdir -p "$WORK"
export PILCFD_DDS_DOMAIN="${PILCFD_DDS_DOMAIN:-$((201 + $$ % 29))}"

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

run_case() {  # name points poll
  local name=$1 points=$2 poll=$3 port summary="$WORK/$1.json"
  port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
  "$MONITOR" --quiet --http "127.0.0.1:$port" --exit-on-end --duration-s $((DURATION + 30)) \
    --json-summary "$summary" 2>"$WORK/$name.monitor.log" &
  local mpid=$!
  pids+=("$mpid")
  "$LOAD" --duration-s "$DURATION" --sources-points "$points" --end-phase 2>"$WORK/$name.load.log" &
  local lpid=$!
  pids+=("$lpid")
  if [[ "$poll" == 1 ]]; then
    # A browser's polling: full series first, then only the rows it lacks (as dashboard.js does).
    python3 - "$port" "$lpid" <<'PY' &
import json, os, sys, time, urllib.request
port, load = sys.argv[1], int(sys.argv[2])
base = f"http://127.0.0.1:{port}"
nxt = {"state": 0, "timing": 0, "pilot_latency": 0, "round_trip": 0}
def alive():
    try:
        os.kill(load, 0)
        return True
    except OSError:
        return False
while alive():
    try:
        urllib.request.urlopen(base + "/api/summary").read()
        q = "&".join(f"{k}={v}" for k, v in nxt.items())
        series = json.loads(urllib.request.urlopen(base + "/api/series?" + q).read())
        nxt = {k: series[k]["next"] for k in nxt}
        urllib.request.urlopen(base + "/metrics").read()
    except OSError:
        pass  # not listening yet
    time.sleep(1)
PY
    pids+=("$!")
  fi
  wait "$lpid" || die "$name: pilcfd-monitor-load failed (see $WORK/$name.load.log)"
  wait "$mpid" || die "$name: pilcfd-monitor failed (see $WORK/$name.monitor.log)"
  python3 - "$name" "$summary" <<'PY'
import json, sys
name, f = sys.argv[1], sys.argv[2]
s = json.load(open(f))
m = s["monitor"]
t = s["topics"]
print(f"{name:10s} cpu {m['cpu_s']:6.2f} s (user {m['cpu_user_s']:.2f}, system {m['cpu_system_s']:.2f}) over "
      f"{s['wall_s']:5.1f} s wall = {100*m['cpu_fraction']:5.2f} % of one core; received: "
      + ", ".join(f"{k} {v['received']}" for k, v in t.items() if v['received']))
print(json.dumps({"case": name, "cpu_s": m["cpu_s"], "wall_s": s["wall_s"], "cpu_fraction": m["cpu_fraction"],
                  "rotor_sources_received": t["RotorSources"]["received"],
                  "aircraft_state_gaps": t["AircraftState"]["sequence_gaps"],
                  "http_requests": sum(sum(c["requests"].values()) for c in m["http_clients"])}))
PY
}

echo "pilcfd-monitor CPU, $DURATION s per case, RotorSources with $POINTS source points (domain $PILCFD_DDS_DOMAIN)"
run_case states 0 0
run_case exchange "$POINTS" 0
run_case dashboard "$POINTS" 1
