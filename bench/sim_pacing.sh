#!/usr/bin/env bash
# Pacing of `pilcfd-sim run --pace realtime` measured from outside the
# simulator: pilcfd-pacing-probe (another process) subscribes to
# AircraftState over DDS while the scenario flies and prints the period
# (mean, p50, p95, max), its jitter and the write -> receive latency of the
# free-flight samples. Figures you report: run it as
#   cpulock exclusive bench/sim_pacing.sh [build-dir] [scenario]
# (default build/release, scenarios/hover_hold.toml: 30 s of free flight).
set -euo pipefail
build=${1:-build/release}
scenario=${2:-scenarios/hover_hold.toml}
sim="$build/sim_server/app/pilcfd-sim"
probe="$build/tests/sim_server/app/pilcfd-pacing-probe"
for exe in "$sim" "$probe"; do
  [[ -x "$exe" ]] || { echo "sim_pacing.sh: $exe not built (cmake --build --preset release)" >&2; exit 2; }
done
# A DDS domain of its own, so that nothing else on the host is measured.
export PILCFD_DDS_DOMAIN=${PILCFD_DDS_DOMAIN:-$((201 + $$ % 30))}
work=$(mktemp -d)
trap 'kill "${probe_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
"$probe" --start-timeout-s 120 > "$work/probe.txt" &
probe_pid=$!
"$sim" run "$scenario" --pace realtime --out "$work/run" > "$work/sim.txt" 2>&1 || {
  echo "sim_pacing.sh: pilcfd-sim failed:" >&2; cat "$work/sim.txt" >&2; exit 1; }
wait "$probe_pid"
probe_pid=
echo "scenario $scenario, pace realtime, DDS domain $PILCFD_DDS_DOMAIN, $(nproc) cores"
cat "$work/probe.txt"
