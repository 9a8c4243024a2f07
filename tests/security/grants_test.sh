#!/usr/bin/env bash
# deploy/security/make-lab-ca.sh, and its grants as Cyclone enforces them, on loopback (no
# namespaces, no root):
#
#   grants_test.sh SEC_PEER SOURCE_DIR
#
# For each role, a participant with the role's identity and grant tries a writer and a reader
# of each of the nine topics (sec_peer grants); the topics Cyclone allows must be exactly the
# policy below: only the cockpit publishes PilotInput, only the sim AircraftState,
# RotorSources and the interop mirror AircraftStateInterop (which no role reads: a foreign
# reader cannot join a secured domain), only the bridge FlowSamples, only the operator (and
# the sim, whose CMD_STOP ends the other processes) SimCommand; the monitor reads the run and
# alone sends ClockProbe, which the sim, the bridge and the cockpit answer with ClockReply.
# A role's grant also works as a second configuration after the host's own (what pilcfd run
# --hosts does: cyclonedds-security-ROLE.xml). Without security everything
# is allowed (which shows the probe can see an allowed writer). First, the script's own
# promises: P-256 keys, certificates and grants with the validity it states, documents that
# verify against the CA, a second run and bad options refused (exit 2) with nothing written.
# Exit 0 or 1.
set -uo pipefail

PEER="$1" SRC="$2"
work="$(mktemp -d /tmp/pilcfd-grants.XXXXXX)"
trap 'rm -rf "$work"' EXIT
export PILCFD_DDS_DOMAIN=$(( 1 + $$ % 200 ))

MAKE_CA="$SRC/deploy/security/make-lab-ca.sh"
"$MAKE_CA" "$work/ca" --days 1 > /dev/null || { echo "make-lab-ca.sh failed"; exit 1; }

failures=0
check() {  # description, then a test command
    local what="$1"; shift
    if "$@"; then echo "ok    $what"; else echo "FAIL  $what"; failures=$((failures + 1)); fi
}
ca="$work/ca"
check "identity keys are EC P-256" \
    bash -c "openssl pkey -in '$ca/cockpit.key' -noout -text | grep -q 'ASN1 OID: prime256v1'"
not_after="$(sed -n 's/^not_after  *\([^ ]*\) UTC/\1/p' "$ca/validity.txt")"
cert_end="$(date -u -d "$(openssl x509 -in "$ca/sim.pem" -noout -enddate | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S)"
check "the certificate ends when validity.txt says ($not_after)" test "$cert_end" = "$not_after"
check "the grant ends when validity.txt says" grep -q "<not_after>$not_after</not_after>" "$ca/permissions-sim.xml"
check "the certificate is signed by the CA" bash -c "openssl verify -CAfile '$ca/ca.pem' '$ca/bridge.pem' > /dev/null"
check "the governance verifies against the CA" \
    bash -c "openssl smime -verify -in '$ca/governance.p7s' -CAfile '$ca/ca.pem' -out /dev/null 2> /dev/null"
before="$(sha256sum "$ca/ca.pem")"
"$MAKE_CA" "$ca" > /dev/null 2>&1
rc=$?
check "a second run into the same folder is refused (exit 2; got $rc)" test $rc = 2
check "... and leaves the CA as it was" test "$(sha256sum "$ca/ca.pem")" = "$before"
"$MAKE_CA" "$work/bad" --days 0 > /dev/null 2>&1
rc=$?
check "--days 0 is refused (exit 2; got $rc), nothing written" test $rc = 2 -a ! -e "$work/bad"
"$MAKE_CA" "$work/bad" --roles sim,pilot > /dev/null 2>&1
rc=$?
check "an unknown role is refused (exit 2; got $rc), nothing written" test $rc = 2 -a ! -e "$work/bad"

# sec_peer grants' order: the six topics of the coupled run, the interop mirror, the clock
# topics (probed by name: they need not exist in the programs yet).
all="PilotInput,AircraftState,RotorSources,FlowSamples,Telemetry,SimCommand,AircraftStateInterop,ClockProbe,ClockReply"
declare -A expected=(
    [sim]="pub=AircraftState,RotorSources,Telemetry,SimCommand,AircraftStateInterop,ClockReply sub=PilotInput,FlowSamples,SimCommand,ClockProbe"
    [cockpit]="pub=PilotInput,Telemetry,ClockReply sub=AircraftState,ClockProbe"
    [bridge]="pub=FlowSamples,Telemetry,ClockReply sub=RotorSources,SimCommand,ClockProbe"
    [monitor]="pub=ClockProbe sub=PilotInput,AircraftState,RotorSources,FlowSamples,Telemetry,SimCommand,ClockReply"
    [operator]="pub=SimCommand sub=Telemetry"
)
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
# pilcfd run --hosts' way: the host's configuration, then the role's own after it.
got="$(CYCLONEDDS_URI="file://$SRC/deploy/cyclonedds/loopback.xml,file://$work/ca/cyclonedds-security-bridge.xml" \
    "$PEER" grants 2>"$work/err")"
check "bridge, its <Security> as a second configuration: $got" test "$got" = "${expected[bridge]}"
expect "no security" "pub=$all sub=$all" ""
if [[ $failures -gt 0 ]]; then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all checks passed"
