#!/usr/bin/env bash
# The coupling study (bench, not CI; docs/cfd_bridge.md, "Coupling study"):
# pilcfd-coupling-bench --study on scenarios/coupling_study_hover_4ft.toml (the 4 ft
# benchmark grid, a fixed rotor hovering, 11,045 points searched per step),
# every variant with the bridge and 2 solver ranks, then one longer coupled
# run for the CPU seconds of every process. The table goes to stderr, the
# JSON files to WORK (default build/bench/coupling/). Figures to report:
# run it as `cpulock exclusive bash bench/coupling/run_study.sh`.
#
#   bash bench/coupling/run_study.sh [--exchanges N] [--brute-force-exchanges N] [--cpu-exchanges N] [--work DIR]
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="$REPO/build/release/cfd_cluster/pilcfd-coupling-bench"
CASE="$REPO/scenarios/coupling_study_hover_4ft.toml"
WORK="$REPO/build/bench/coupling"
EXCHANGES=40
BRUTE=8
CPU_EXCHANGES=250

die() { echo "run_study.sh: error: $*" >&2; exit 1; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --exchanges) EXCHANGES="${2:?}"; shift 2 ;;
    --brute-force-exchanges) BRUTE="${2:?}"; shift 2 ;;
    --cpu-exchanges) CPU_EXCHANGES="${2:?}"; shift 2 ;;
    --work) WORK="${2:?}"; shift 2 ;;
    *) die "unknown option $1" ;;
  esac
done
[[ -x "$BENCH" ]] || die "$BENCH not built (cmake --build --preset release)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export PILCFD_DDS_DOMAIN="${PILCFD_DDS_DOMAIN:-$((200 + $$ % 30))}"
mkdir -p "$WORK"

"$BENCH" --case "$CASE" --study --exchanges "$EXCHANGES" --study-brute-force-exchanges "$BRUTE" \
  --out "$WORK/study" --json > "$WORK/study.json"
"$BENCH" --case "$CASE" --exchanges "$CPU_EXCHANGES" --out "$WORK/cpu_run" --json > "$WORK/cpu_run.json"
/usr/bin/python3 - "$WORK/cpu_run.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
wall = j["job_wall_s"]
print(f"coupled run, {j['exchanges']} exchanges ({j['sim_time_s']:.2f} s simulated), the job {wall:.2f} s from start to exit, "
      f"{j['wall_s_per_exchange']:.4f} s per exchange; disk inflow {j['disk_downwash_over_vh_last10']:.3f} v_h at the end",
      file=sys.stderr)
for name, cpu in sorted(j["process_cpu_s"].items()):
    print(f"  {name:24s} {cpu:7.2f} CPU s  ({100 * cpu / wall:5.1f} % of one core over the run)", file=sys.stderr)
PY
echo "JSON: $WORK/study.json $WORK/cpu_run.json" >&2
