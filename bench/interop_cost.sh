#!/usr/bin/env bash
# What the interop profile costs pilcfd-sim (docs/deploy.md "Foreign DDS
# readers"): scenarios/hover_hold.toml (30 s) flown in turn with
# --interop-rate-hz 0 (off), 10 (the documented rate) and 100 (every step,
# to lift the per-sample cost above the run-to-run noise), each with
# pilcfd-fastdds-echo reading the mirror when it is built. Prints the sim's
# CPU seconds per run (summary.json's process_cpu_s), the medians, the cost
# per sample and per simulated second at 10 Hz, and the echo tool's own CPU.
#
#   bash bench/interop_cost.sh [--repeat N] [--pace realtime|scaled:F] [--build DIR]
set -euo pipefail

repeat=3
pace=realtime
build=build/release
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --pace) pace="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    *) echo "interop_cost.sh: unknown option $1 (--repeat N, --pace P, --build DIR)" >&2; exit 2 ;;
  esac
done
if ! [[ "$repeat" =~ ^[1-9][0-9]?$ ]]; then
  echo "interop_cost.sh: --repeat must be a whole number in [1, 99], not '$repeat'" >&2
  exit 2
fi
sim="$build/sim_server/app/pilcfd-sim"
echo_tool="$build/net/fastdds/pilcfd-fastdds-echo"
[[ -x "$sim" ]] || { echo "interop_cost.sh: $sim not built" >&2; exit 2; }
[[ -x "$echo_tool" ]] || echo_tool=""
scenario=scenarios/hover_hold.toml
duration_s=30
tmp=$(mktemp -d)
tool_pid=""
cleanup() {
  if [[ -n "$tool_pid" ]]; then kill -TERM "$tool_pid" 2>/dev/null || true; wait "$tool_pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
export PILCFD_DDS_DOMAIN=$((201 + $$ % 29))
tick=$(getconf CLK_TCK)

# CPU seconds (user + system) of a running process.
cpu_of() { awk -v t="$tick" '{ print ($14 + $15) / t }' "/proc/$1/stat"; }

declare -A cpu
for ((i = 1; i <= repeat; ++i)); do
  for rate in 0 10 100; do
    tool_cpu="-"
    if [[ -n "$echo_tool" ]]; then
      "$echo_tool" --out "$tmp/echo.jsonl" >"$tmp/echo.out" 2>"$tmp/echo.err" &
      tool_pid=$!
      sleep 0.5
    fi
    "$sim" run "$scenario" --out "$tmp/run" --overwrite --pace "$pace" --interop-rate-hz "$rate" \
      --progress none >"$tmp/sim.out" 2>&1
    c=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['process_cpu_s']['pilcfd-sim'])" \
      "$tmp/run/summary.json")
    if [[ -n "$tool_pid" ]]; then
      sleep 0.5
      tool_cpu=$(cpu_of "$tool_pid")
      kill -TERM "$tool_pid"
      wait "$tool_pid" || true
      tool_pid=""
      samples=$(wc -l <"$tmp/echo.jsonl")
    else
      samples="-"
    fi
    cpu[$rate]+="$c "
    printf 'run %d  interop %3s Hz  pilcfd-sim CPU %.3f s  echo tool: %s samples, CPU %s s\n' \
      "$i" "$rate" "$c" "$samples" "$tool_cpu"
  done
done

/usr/bin/python3 - "$duration_s" "${cpu[0]}" "${cpu[10]}" "${cpu[100]}" <<'PY'
import statistics, sys
T = float(sys.argv[1])
off, ten, hundred = ([float(x) for x in a.split()] for a in sys.argv[2:5])
m0, m10, m100 = (statistics.median(v) for v in (off, ten, hundred))
per_sample = (m100 - m0) / (100 * T)
print(f"median pilcfd-sim CPU over {T:.0f} s: off {m0:.3f} s, 10 Hz {m10:.3f} s, 100 Hz {m100:.3f} s")
print(f"per interop sample (from 100 Hz - off): {per_sample * 1e6:.1f} us of CPU")
print(f"at 10 Hz: {10 * per_sample * 100:.3f} % of a core (measured 10 Hz - off: {(m10 - m0) / T * 100:.3f} %)")
PY
