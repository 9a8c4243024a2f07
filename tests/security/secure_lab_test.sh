#!/usr/bin/env bash
# DDS Security across the namespace lab (docs/deploy.md, "Security"):
#
#   secure_lab_test.sh PILCFD_SIM SEC_PEER SOURCE_DIR PILCFD_MONITOR PILCFD_COCKPIT
#
# A lab CA (deploy/security/make-lab-ca.sh) and a second, foreign one; the five-host lab
# (deploy/lab/netns.sh) with secure configurations: pilcfd-sim (role sim) on the sim host,
# a cockpit peer on the cockpit host, a monitor peer on the bridge host, the operator on the
# sim host (its own participant, operator identity); node1 holds a participant with no
# identity (the plain lab config), node2 one with a cockpit and an operator identity of the
# foreign CA. pilcfd-sim flies piloted_hover in real time; pilcfd-monitor (role monitor)
# watches from the bridge host throughout and pilcfd-cockpit (role cockpit) flies a pilot
# script at the end. Checked, in order:
#   1. the allowed reads: the cockpit and the monitor read AircraftState, the monitor the
#      sim's Telemetry; the outsiders (node1, node2) see no writer and no sample;
#   2. the refused writes: the outsiders publish PilotInput and SimCommand CMD_STOP; a valid
#      cockpit tries to publish SimCommand (Cyclone refuses it when the topic is made). The
#      sim applies none of it (the monitor sees pilot_input_sequence 0 and inceptor_hold in
#      every state, the sim's pilot_inputs_received stays 0) and keeps flying;
#   3. the allowed writes: the cockpit's PilotInput reaches the sim (applied sequence > 0,
#      counter > 0), from the peer and from pilcfd-cockpit; the operator's CMD_STOP ends the
#      run (exit status 4: stopped) and the monitor's (exit 0), whose monitor.json counts the
#      states, the pilot inputs and the commands it read;
#   4. the loopback default stays local: a second pilcfd-sim on the sim host without
#      CYCLONEDDS_URI (the embedded loopback configuration; Cyclone 0.10.2 still binds its
#      unicast sockets to every address) matches no reader or writer of a participant on
#      node1 that names the sim host as a peer, and is not stopped by its CMD_STOP.
# Exit 0 when all hold, 1 on a failed check, 77 (skip) where `ip netns` is not permitted.
set -uo pipefail

SIM="$1" PEER="$2" SRC="$3" MONITOR="$4" COCKPIT="$5"
NETNS="$SRC/deploy/lab/netns.sh"
MAKE_CA="$SRC/deploy/security/make-lab-ca.sh"

export PILCFD_LAB="i19sec-$$"
probe="${PILCFD_LAB}-probe"
if ! ip netns add "$probe" 2>/dev/null; then
    echo "SKIP: ip netns is not permitted here (needs root); the secure lab test cannot run"
    exit 77
fi
ip netns del "$probe"

work="$(mktemp -d /tmp/pilcfd-secure-lab.XXXXXX)"
sim_pid=""
monitor_pid=""
cleanup() {
    [[ -n "$sim_pid" ]] && kill "$sim_pid" 2>/dev/null
    [[ -n "$monitor_pid" ]] && kill "$monitor_pid" 2>/dev/null
    "$NETNS" down
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

failures=0
check() {  # description, then a test expression
    local what="$1"; shift
    if "$@"; then echo "ok    $what"; else echo "FAIL  $what"; failures=$((failures + 1)); fi
}
# The value of key=VALUE in a peer's result line.
field() { sed -n "s/.*\b$2=\([^ ]*\).*/\1/p" <<< "$1"; }

"$MAKE_CA" "$work/ca" --days 2 > /dev/null || { echo "make-lab-ca.sh failed"; exit 1; }
"$MAKE_CA" "$work/foreign" --days 2 --roles cockpit,operator > /dev/null || { echo "make-lab-ca.sh (foreign) failed"; exit 1; }

"$NETNS" up || { echo "netns.sh up failed"; exit 1; }
# One configuration per participant: HOST's lab config with ROLE's <Security> (or none).
config() {  # name host ca_dir|"" role
    local xml=""
    [[ -n "$3" ]] && xml="$3/security-$4.xml"
    local out
    out="$(PILCFD_LAB_SECURITY_XML="$xml" "$NETNS" dds-config "$2")" || exit 1
    cp "$out" "$work/$1.xml"
}
config sim sim "$work/ca" sim
config operator sim "$work/ca" operator
config cockpit cockpit "$work/ca" cockpit
config monitor bridge "$work/ca" monitor
config intruder node1 "" ""
config foreign_cockpit node2 "$work/foreign" cockpit
config foreign_operator node2 "$work/foreign" operator

# on NAME HOST CMD...: runs CMD in HOST with NAME's configuration; a fresh domain per run.
domain=$(( 1 + $$ % 200 ))
on() {
    local name="$1" host="$2"; shift 2
    CYCLONEDDS_URI="file://$work/$name.xml" PILCFD_DDS_DOMAIN=$domain timeout 60 "$NETNS" exec "$host" "$@"
}

# The sim directly under timeout (not in a subshell), so that $! is what cleanup kills.
CYCLONEDDS_URI="file://$work/sim.xml" PILCFD_DDS_DOMAIN=$domain timeout 150 "$NETNS" exec sim \
    "$SIM" run "$SRC/scenarios/piloted_hover.toml" --pace realtime --out "$work/run" > "$work/sim.log" 2>&1 &
sim_pid=$!
CYCLONEDDS_URI="file://$work/monitor.xml" PILCFD_DDS_DOMAIN=$domain timeout 150 "$NETNS" exec bridge \
    "$MONITOR" --quiet --exit-on-end --json-summary "$work/monitor.json" > "$work/monitor.log" 2>&1 &
monitor_pid=$!

# start_watch FILE SECONDS: the monitor watches for SECONDS once it matched the sim's
# AircraftState writer (the secure handshake of a new participant takes a second or two);
# returns when its window has started.
start_watch() {
    on monitor bridge "$PEER" watch "$2" 30 > "$1" 2>&1 &
    m=$!
    for _ in $(seq 400); do
        grep -q '^watching' "$1" && return 0
        kill -0 $m 2>/dev/null || break
        sleep 0.1
    done
    echo "the monitor did not match the sim's AircraftState writer"; cat "$1"; exit 1
}

# 1. Reads.
start_watch "$work/monitor1" 4
on intruder node1 "$PEER" watch 4 > "$work/intruder1" 2>&1 &
i1=$!
on foreign_cockpit node2 "$PEER" watch 4 > "$work/foreign1" 2>&1 &
f1=$!
r_cockpit="$(on cockpit cockpit "$PEER" watch 4 30 2>&1 | tail -1)"
wait $m $i1 $f1
r_monitor="$(tail -1 "$work/monitor1")"; r_intruder="$(tail -1 "$work/intruder1")"; r_foreign="$(tail -1 "$work/foreign1")"
echo "cockpit:  $r_cockpit"; echo "monitor:  $r_monitor"; echo "intruder: $r_intruder"; echo "foreign:  $r_foreign"
# The peers take every 20 ms from a keep-last-1 reader of the 100 Hz stream: at most 50 a second.
check "cockpit reads AircraftState (>= 150 states in 4 s)" test "$(field "$r_cockpit" states)" -ge 150
check "monitor reads AircraftState (>= 150 states in 4 s)" test "$(field "$r_monitor" states)" -ge 150
check "monitor reads the sim's Telemetry (pilot_inputs_received 0 so far)" test "$(field "$r_monitor" sim_pilot_inputs)" = 0
check "no-identity participant: no AircraftState writer matched" test "$(field "$r_intruder" state_writers)" = 0
check "no-identity participant: no AircraftState sample" test "$(field "$r_intruder" states)" = 0
check "foreign-CA participant: no AircraftState writer matched" test "$(field "$r_foreign" state_writers)" = 0
check "foreign-CA participant: no AircraftState sample" test "$(field "$r_foreign" states)" = 0

# 2. Refused writes, watched by the monitor.
start_watch "$work/monitor2" 6
on intruder node1 "$PEER" inject 5 > "$work/intruder2" 2>&1 &
i2=$!
on foreign_cockpit node2 "$PEER" inject 5 > "$work/foreign2" 2>&1 &
f2=$!
on foreign_operator node2 "$PEER" command stop 4 > "$work/foreign3" 2>&1 &
f3=$!
r_cockpit_cmd="$(on cockpit cockpit "$PEER" command stop 4 2>&1)"
wait $m $i2 $f2 $f3
r_monitor="$(tail -1 "$work/monitor2")"; r_intruder="$(tail -1 "$work/intruder2")"
r_foreign="$(tail -1 "$work/foreign2")"; r_foreign_op="$(tail -1 "$work/foreign3")"
echo "monitor:          $r_monitor"; echo "intruder:         $r_intruder"; echo "foreign cockpit:  $r_foreign"
echo "foreign operator: $r_foreign_op"; echo "cockpit command:  $r_cockpit_cmd"
check "no-identity participant wrote PilotInput (locally) and no reader matched" \
    test "$(field "$r_intruder" pilot_written)" -gt 0 -a "$(field "$r_intruder" pilot_readers)" = 0
check "no-identity participant wrote CMD_STOP and no reader matched" \
    test "$(field "$r_intruder" commands_written)" -gt 0 -a "$(field "$r_intruder" command_readers)" = 0
check "foreign-CA cockpit: no PilotInput reader matched" test "$(field "$r_foreign" pilot_readers)" = 0
check "foreign-CA operator: no SimCommand reader matched" test "$(field "$r_foreign_op" command_readers)" = 0
check "valid cockpit: SimCommand refused by Cyclone" grep -q "command_writer=refused" <<< "$r_cockpit_cmd"
check "the sim applied no injected PilotInput (sequence 0, every state on hold)" \
    test "$(field "$r_monitor" max_pilot_sequence)" = 0 -a "$(field "$r_monitor" holds)" = "$(field "$r_monitor" states)"
check "the monitor watched the sim throughout (>= 225 states in 6 s)" test "$(field "$r_monitor" states)" -ge 225
check "the sim received no PilotInput (its pilot_inputs_received)" test "$(field "$r_monitor" sim_pilot_inputs)" = 0
check "the sim is still flying after the injected CMD_STOPs" kill -0 "$sim_pid"

# 3. Allowed writes.
start_watch "$work/monitor3" 5
r_pilot="$(on cockpit cockpit "$PEER" pilot 4 2>&1)"
wait $m
r_monitor="$(tail -1 "$work/monitor3")"
echo "cockpit pilot: $r_pilot"; echo "monitor:       $r_monitor"
check "the cockpit's PilotInput is applied by the sim (sequence > 0, seen by the cockpit)" \
    test "$(field "$r_pilot" max_pilot_sequence)" -gt 0
check "the monitor sees the sim apply it" test "$(field "$r_monitor" max_pilot_sequence)" -gt 0
check "the sim's pilot_inputs_received counts it (> 50 of 200 sent)" test "$(field "$r_monitor" sim_pilot_inputs)" -gt 50

on cockpit cockpit "$COCKPIT" --pilot-script "$SRC/bench/piloted_hover_pilot.csv" --duration-s 4 \
    > "$work/cockpit.log" 2>&1
cockpit_rc=$?
r_cockpit_prog="$(grep 'stopped after' "$work/cockpit.log")"
echo "pilcfd-cockpit: $r_cockpit_prog"
cockpit_states="$(sed -n 's/.* \([0-9]*\) states.*/\1/p' <<< "$r_cockpit_prog")"
check "pilcfd-cockpit ran with its identity (exit 0) and read AircraftState (>= 100 states)" \
    test "$cockpit_rc" = 0 -a "${cockpit_states:-0}" -ge 100

r_op="$(on operator sim "$PEER" command stop 10 2>&1)"
echo "operator: $r_op"
check "operator: SimCommand writer made and matched a reader" test "$(field "$r_op" matched_in_time)" = 1
sim_rc=124
for _ in $(seq 150); do
    if ! kill -0 "$sim_pid" 2>/dev/null; then wait "$sim_pid"; sim_rc=$?; break; fi
    sleep 0.1
done
sim_pid=""
check "the operator's CMD_STOP ends the run (exit 4, stopped; got $sim_rc)" test "$sim_rc" = 4
check "the sim says why it stopped" grep -q "sec_peer" "$work/run/summary.json"
monitor_rc=124
for _ in $(seq 100); do
    if ! kill -0 "$monitor_pid" 2>/dev/null; then wait "$monitor_pid"; monitor_rc=$?; break; fi
    sleep 0.1
done
monitor_pid=""
check "pilcfd-monitor ends on the run's end (exit 0; got $monitor_rc)" test "$monitor_rc" = 0
# What the monitor read: states, the pilot inputs of the peer and of pilcfd-cockpit (>= 200 of
# them), the commands.
r_mon_json="$(/usr/bin/python3 -c '
import json, sys
t = json.load(open(sys.argv[1]))["topics"]
print(" ".join("%s=%s" % (k, t[k]["received"]) for k in ("AircraftState", "PilotInput", "SimCommand", "Telemetry")))
' "$work/monitor.json" 2>&1)"
echo "pilcfd-monitor read: $r_mon_json"
check "pilcfd-monitor read AircraftState (>= 1000)" test "$(field "$r_mon_json" AircraftState)" -ge 1000
check "pilcfd-monitor read the cockpits' PilotInput (>= 200)" test "$(field "$r_mon_json" PilotInput)" -ge 200
# It ends 0.5 s after the first CMD_STOP it reads (the operator's, or the sim's that follows it).
check "pilcfd-monitor read SimCommand" test "$(field "$r_mon_json" SimCommand)" -ge 1
check "pilcfd-monitor ended on the operator's CMD_STOP (its exit_reason)" \
    grep -q '"exit_reason": "SimCommand CMD_STOP for \* (.*sec_peer)"' "$work/monitor.json"
check "pilcfd-monitor read Telemetry" test "$(field "$r_mon_json" Telemetry)" -ge 5

# 4. The loopback default.
env -u CYCLONEDDS_URI PILCFD_DDS_DOMAIN=$domain timeout 60 "$NETNS" exec sim \
    "$SIM" run "$SRC/scenarios/piloted_hover.toml" --pace realtime --out "$work/run_loopback" \
    > "$work/sim_loopback.log" 2>&1 &
sim_pid=$!
sleep 2
r_intruder="$(on intruder node1 "$PEER" inject 5 2>&1 | tail -1)"
echo "intruder vs loopback sim: $r_intruder"
check "loopback sim: no AircraftState writer matched on node1" test "$(field "$r_intruder" state_writers)" = 0
check "loopback sim: no PilotInput / SimCommand reader matched from node1" \
    test "$(field "$r_intruder" pilot_readers)" = 0 -a "$(field "$r_intruder" command_readers)" = 0
check "loopback sim: still flying after node1's CMD_STOPs" kill -0 "$sim_pid"
kill "$sim_pid" 2>/dev/null; wait "$sim_pid" 2>/dev/null; sim_pid=""

if [[ $failures -gt 0 ]]; then
    echo "--- sim log"; tail -20 "$work/sim.log"
    echo "$failures check(s) failed"
    exit 1
fi
echo "all checks passed"
