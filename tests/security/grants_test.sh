#!/usr/bin/env bash
# The grants of deploy/security/make-lab-ca.sh as Cyclone enforces them, on loopback (no
# namespaces, no root):
#
#   grants_test.sh SEC_PEER SOURCE_DIR
#
# For each role, a participant with the role's identity and grant tries a writer and a reader
# of each of the six topics (sec_peer grants); the topics Cyclone allows must be exactly the
# policy below: only the cockpit publishes PilotInput, only the sim AircraftState and
# RotorSources, only the bridge FlowSamples, only the operator (and the sim, whose CMD_STOP
# ends the other processes) SimCommand; the monitor only reads. Without security everything
# is allowed (which shows the probe can see an allowed writer). Exit 0 or 1.
set -uo pipefail

PEER="$1" SRC="$2"
work="$(mktemp -d /tmp/pilcfd-grants.XXXXXX)"
trap 'rm -rf "$work"' EXIT
export PILCFD_DDS_DOMAIN=$(( 1 + $$ % 200 ))

"$SRC/deploy/security/make-lab-ca.sh" "$work/ca" --days 1 > /dev/null || { echo "make-lab-ca.sh failed"; exit 1; }

all="PilotInput,AircraftState,RotorSources,FlowSamples,Telemetry,SimCommand"
declare -A expected=(
    [sim]="pub=AircraftState,RotorSources,Telemetry,SimCommand sub=PilotInput,FlowSamples,SimCommand"
    [cockpit]="pub=PilotInput,Telemetry sub=AircraftState"
    [bridge]="pub=FlowSamples,Telemetry sub=RotorSources,SimCommand"
    [monitor]="pub=- sub=$all"
    [operator]="pub=SimCommand sub=Telemetry"
)
failures=0
expect() {  # name, expected line, config file ("" for none)
    local got
    if [[ -n "$3" ]]; then
        got="$(CYCLONEDDS_URI="file://$3" "$PEER" grants 2>"$work/err")"
    else
        got="$(env -u CYCLONEDDS_URI "$PEER" grants 2>"$work/err")"
    fi
    if [[ "$got" == "$2" ]]; then
        echo "ok    $1: $got"
    else
        echo "FAIL  $1: got '$got', expected '$2'"; cat "$work/err"; failures=$((failures + 1))
    fi
}
for role in sim cockpit bridge monitor operator; do
    # The loopback configuration with the role's <Security> element in its Domain.
    awk -v frag="$work/ca/security-$role.xml" \
        '/<\/Domain>/ { while ((getline line < frag) > 0) print line } { print }' \
        "$SRC/deploy/cyclonedds/loopback.xml" > "$work/$role.xml"
    expect "$role" "${expected[$role]}" "$work/$role.xml"
done
expect "no security" "pub=$all sub=$all" ""
if [[ $failures -gt 0 ]]; then
    echo "$failures role(s) differ"
    exit 1
fi
echo "all grants as the policy says"
