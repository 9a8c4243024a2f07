#!/usr/bin/env bash
# The bridge's wake-ups (bench/bridge_cost.sh --wakeups): runs in mpirun's
# place of pilcfd-cfd-bridge as
#   bash bench/bridge_cost_wakeups.sh SNAPSHOTS BRIDGE_EXE [bridge options]
# and becomes the bridge (exec: mpirun's signals reach it as before) after
# starting a sampler that appends every thread's id, name and
# context-switch counts (/proc/PID/task/*/status: voluntary_ctxt_switches,
# each a sleep the thread woke from; nonvoluntary_ctxt_switches, each a
# preemption) to SNAPSHOTS every 0.1 s while the bridge lives. A thread's
# last line is what it had done 0.1 s or less before it ended (Cyclone's
# threads end before the process does): bench/bridge_cost_report.py
# --wakeups takes the last line of each thread.
set -euo pipefail
snap="${1:?SNAPSHOTS}"
exe="${2:?BRIDGE_EXE}"
shift 2
pid=$$
: > "$snap"
(
  while [[ -d /proc/$pid ]]; do
    for t in /proc/$pid/task/*; do
      { n=$(cat "$t/comm") && v=$(awk '/^voluntary_ctxt_switches/ {print $2}' "$t/status") &&
        i=$(awk '/^nonvoluntary_ctxt_switches/ {print $2}' "$t/status") && echo "${t##*/} $n $v $i" >> "$snap"; } 2>/dev/null || true
    done
    sleep 0.1
  done
) < /dev/null > /dev/null 2>&1 &
exec "$exe" "$@"
