#!/usr/bin/env bash
# Fault bench (bench, not CI; needs root): the coupled smoke topology in the
# namespace lab, started host by host with `netns.sh exec` (pilcfd-sim and
# pilcfd-monitor in sim, pilcfd-cockpit replaying bench/piloted_hover_pilot.csv
# in cockpit, `mpirun -np 1 pilcfd-cfd-bridge : -np 2 pilcfd-cfd-solver` in
# bridge), realtime pacing, one fresh lab per fault, and each fault injected
# while it flies; then its figures, and a check that the run folder is
# complete and readable. Faults (--faults, default all, in this order):
#   none     the baseline
#   delay    20 ms +- 5 ms (normal; --delay "D J" sets them) each way on the
#            bridge's link (the sim-bridge path), from the start
#   loss     5 % each way on the bridge's and the cockpit's links, from the start
#   cut      the bridge's link cut at flight time ~5 s, restored 3 s later
#   rank     a solver rank (MPI rank 2, the second solver) killed (SIGKILL) at ~5 s
#   bridge   pilcfd-cfd-bridge killed (SIGKILL) at ~5 s
#   cockpit  pilcfd-cockpit killed (SIGKILL) at ~5 s
# The links of bridge and cockpit are emulated (pilcfd-linkem), so this runs
# on a kernel without sch_netem. Times "after" an injection are the bench's
# own clock: each process's output lines are stamped as they arrive.
#
#   deploy/lab/fault-bench.sh [--out DIR] [--build DIR] [--faults "none delay ..."] [--delay "D J"]
#                             [--pace realtime|scaled:F]
# --pace scaled:F (F x real time; a piloted flight cannot be lockstep): the
# sim waits for each reply (up to cfd_timeout_s, 5 s), so a kill's
# detection does not depend on whether the CFD keeps up with real time on
# a loaded machine.
# PILCFD_LAB, when set, is the prefix of the labs' names (PREFIX-FAULT).
#
# The scenario is scenarios/hover_ige_1R_smoke.toml made lighter so that the
# CFD can keep up with real time on 2 cores not loaded by others (under a
# heavy load it cannot, and the rotor flies on its own inflow throughout:
# docs/deploy.md "Faults"; --pace scaled:F then shows the kills): a 144 x 144 x 96 ft box
# around the same 8 ft core, piloted, 1 s freeze + 14 s, staleness limit
# 0.5 s, a checkpoint every 50 CFD steps (written in OUT/scenario.toml).
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$REPO/build/release"
OUT="$REPO/build/bench/fault_bench"
FAULTS="none delay loss cut rank bridge cockpit"
DELAY="20ms 5ms"
PACE="realtime"
die() { echo "fault-bench.sh: error: $*" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --out) OUT="${2:?}"; shift 2 ;;
        --build) BUILD="${2:?}"; shift 2 ;;
        --faults) FAULTS="${2:?}"; shift 2 ;;
        --delay) DELAY="${2:?}"; shift 2 ;;
        --pace) PACE="${2:?}"; shift 2 ;;
        -h|--help) sed -n '2,34p' "$0"; exit 0 ;;
        *) die "unknown option '$1' (see --help)" ;;
    esac
done
for f in $FAULTS; do
    [[ " none delay loss cut rank bridge cockpit " == *" $f "* ]] \
        || die "--faults: '$f' is not one of none delay loss cut rank bridge cockpit"
done
SIM="$BUILD/sim_server/app/pilcfd-sim"
MONITOR="$BUILD/monitor/pilcfd-monitor"
COCKPIT="$BUILD/cockpit_bridge/app/pilcfd-cockpit"
BRIDGE="$BUILD/cfd_cluster/pilcfd-cfd-bridge"
SOLVER="$BUILD/cfd_cluster/pilcfd-cfd-solver"
export PILCFD_LINKEM="$BUILD/deploy/lab/linkem/pilcfd-linkem"
for exe in "$SIM" "$MONITOR" "$COCKPIT" "$BRIDGE" "$SOLVER" "$PILCFD_LINKEM"; do
    [[ -x "$exe" ]] || die "$exe not found: build first (cmake --build --preset release --target pilcfd-sim pilcfd-monitor pilcfd-cockpit pilcfd-cfd-bridge pilcfd-cfd-solver pilcfd-linkem)"
done
[[ "$(id -u)" == 0 ]] || die "needs root (network namespaces)"
NETNS="$REPO/deploy/lab/netns.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export PILCFD_LAB_EMULATED="bridge cockpit"
LAB_PREFIX="${PILCFD_LAB:-fb$$}"   # each fault's lab: PREFIX-FAULT
FLIGHT_S=15        # freeze 1 s + free flight 14 s
INJECT_AT_S=5      # wall seconds after the flight began
CUT_FOR_S=3

rm -rf "$OUT"
mkdir -p "$OUT"
SCENARIO="$OUT/scenario.toml"
sed -e "0,/^name = .*/s||name = \"fault_bench\"|" \
    -e "s|^description = .*|description = \"fault bench: hover_ige_1R_smoke, lighter box, piloted, realtime\"|" \
    -e "s|data_dir = \"../data/uh60a\"|data_dir = \"$REPO/data/uh60a\"|" \
    -e "s|^free_flight_s = .*|free_flight_s = $((FLIGHT_S - 1))|" \
    -e "s|^mode = \"position_hold\"|mode = \"piloted\"|" \
    -e "s|^pace = .*|pace = \"realtime\"|" \
    -e "s|^staleness_limit_s = .*|staleness_limit_s = 0.5|" \
    -e "s|^domain_min_ft = .*|domain_min_ft = [-72.0, -72.0, 0.0]|" \
    -e "s|^domain_max_ft = .*|domain_max_ft = [72.0, 72.0, 96.0]|" \
    -e "s|^core_min_ft = .*|core_min_ft = [-40.0, -40.0, 0.0]|" \
    -e "s|^core_max_ft = .*|core_max_ft = [40.0, 40.0, 56.0]|" \
    -e "s|^dir = \"runs/hover_ige_1R_smoke/cfd\"|dir = \"$OUT/unused_cfd\"\ncheckpoint_every_steps = 50|" \
    "$REPO/scenarios/hover_ige_1R_smoke.toml" > "$SCENARIO"

# Every line a process writes, stamped with the wall clock as it arrives.
stamp() { local l; while IFS= read -r l; do printf '%s %s\n' "$EPOCHREALTIME" "$l"; done; }

pids=()
lab_name=""
cleanup() {
    local p
    for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
    sleep 1
    for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
    pids=()
    [[ -n "$lab_name" ]] && PILCFD_LAB="$lab_name" "$NETNS" down
    lab_name=""
}
trap cleanup EXIT INT TERM

# The processes of this run whose command line begins with $1 (the
# program's path, then its own run folder: mpirun's line, which holds the
# same words further on, is not one of them), oldest first.
pid_of() { pgrep -f "$1" | sort -n; }

run_fault() {
    local fault="$1" d="$OUT/$1"
    mkdir -p "$d"
    lab_name="${LAB_PREFIX}-${fault}"
    export PILCFD_LAB="$lab_name"
    "$NETNS" up
    local h; for h in sim cockpit bridge; do "$NETNS" dds-config "$h" > /dev/null; done
    local cfg="/run/pilcfd-lab/${PILCFD_LAB}"
    case "$fault" in
        delay) "$NETNS" netem bridge delay $DELAY distribution normal ;;
        loss) "$NETNS" netem bridge loss 5%; "$NETNS" netem cockpit loss 5% ;;
    esac
    echo "$EPOCHREALTIME start" > "$d/events.log"
    "$NETNS" exec bridge env CYCLONEDDS_URI="file://$cfg/cyclonedds-bridge.xml" \
        mpirun --oversubscribe -np 1 "$BRIDGE" --case "$SCENARIO" --out "$d/cfd" : \
        -np 2 "$SOLVER" --case "$SCENARIO" --out "$d/cfd" > >(stamp > "$d/cfd.log") 2>&1 &
    pids+=($!)
    "$NETNS" exec sim env CYCLONEDDS_URI="file://$cfg/cyclonedds-sim.xml" \
        "$MONITOR" --quiet --exit-on-end --json-summary "$d/monitor.json" > "$d/monitor.log" 2>&1 &
    pids+=($!)
    "$NETNS" exec sim env CYCLONEDDS_URI="file://$cfg/cyclonedds-sim.xml" \
        "$SIM" run "$SCENARIO" --pace "$PACE" --out "$d/run" --progress lines > >(stamp > "$d/sim.log") 2>&1 &
    local sim_pid=$!
    pids+=("$sim_pid")
    "$NETNS" exec cockpit env CYCLONEDDS_URI="file://$cfg/cyclonedds-cockpit.xml" \
        "$COCKPIT" --pilot-script "$REPO/bench/piloted_hover_pilot.csv" --duration-s $((FLIGHT_S + 150)) \
        > >(stamp > "$d/cockpit.log") 2>&1 &
    pids+=($!)
    # The flight begins once the sim has its bridge and has trimmed.
    local i
    for i in $(seq 1 1500); do
        grep -q "trimmed" "$d/sim.log" 2>/dev/null && break
        kill -0 "$sim_pid" 2>/dev/null || break
        sleep 0.1
    done
    grep -q "trimmed" "$d/sim.log" || { echo "fault-bench.sh: $fault: the flight never began (see $d/sim.log)" >&2; cleanup; return 1; }
    echo "$EPOCHREALTIME flight" >> "$d/events.log"
    sleep "$INJECT_AT_S"
    local victim=""
    case "$fault" in
        cut)
            "$NETNS" cut bridge; echo "$EPOCHREALTIME inject cut" >> "$d/events.log"
            sleep "$CUT_FOR_S"
            "$NETNS" restore bridge; echo "$EPOCHREALTIME restore" >> "$d/events.log" ;;
        rank) victim="$(pid_of "^$SOLVER --case $SCENARIO --out $d/cfd" | sed -n 2p)" ;;  # MPI rank 2
        bridge) victim="$(pid_of "^$BRIDGE --case $SCENARIO --out $d/cfd" | head -1)" ;;
        cockpit) victim="$(pid_of "^$COCKPIT --pilot-script $REPO/bench/piloted_hover_pilot.csv" | head -1)" ;;
    esac
    if [[ -n "$victim" ]]; then
        kill -KILL "$victim"; echo "$EPOCHREALTIME inject kill $victim" >> "$d/events.log"
    elif [[ "$fault" =~ ^(rank|bridge|cockpit)$ ]]; then
        echo "fault-bench.sh: $fault: no process to kill" >&2
    fi
    # The flight to its end (realtime: FLIGHT_S plus the sim's own set-up).
    for i in $(seq 1 2400); do kill -0 "$sim_pid" 2>/dev/null || break; sleep 0.1; done
    echo "$EPOCHREALTIME sim_ended" >> "$d/events.log"
    # The bridge ends on the sim's CMD_STOP, the monitor on PHASE_ENDED.
    for i in $(seq 1 200); do
        local left=0 p
        for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && [[ "$p" != "$sim_pid" ]] && left=1; done
        (( left )) || break
        sleep 0.1
    done
    # The emulator's own counters of the bridge's link (frames dropped).
    local pb; pb="$(cat "/run/pilcfd-lab/${PILCFD_LAB}/linkem-bridge.pid")"
    kill -USR1 "$pb" 2>/dev/null && sleep 0.2
    cp "/run/pilcfd-lab/${PILCFD_LAB}/linkem-bridge.stats" "$d/linkem-bridge.stats" 2>/dev/null || true
    cleanup
}

"$PILCFD_LINKEM" --check delay $DELAY > /dev/null || die "--delay: '$DELAY' is not D J (e.g. \"20ms 5ms\")"
[[ "$PACE" == realtime || "$PACE" =~ ^scaled:[0-9.]+$ ]] || die "--pace: '$PACE' is not realtime or scaled:F"
echo "fault-bench.sh: faults: $FAULTS (delay $DELAY); $FLIGHT_S s flights at $PACE pacing; -> $OUT"
for f in $FAULTS; do
    echo "fault-bench.sh: $f ..."
    run_fault "$f" || true
done
/usr/bin/python3 "$REPO/deploy/lab/fault_figures.py" "$OUT" $FAULTS
