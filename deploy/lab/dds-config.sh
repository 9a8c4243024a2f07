#!/usr/bin/env bash
# One lab host's Cyclone DDS configuration, by its role, on stdout:
#   dds-config.sh ROLE ADDRESS PEER...
# ROLE: flight (pilcfd-sim, and pilcfd-monitor beside it), cockpit
# (pilcfd-cockpit, the image generator), bridge (pilcfd-cfd-bridge; the
# cluster nodes too), operator (a host of its own for pilcfd-monitor and the
# SimCommand tools). ADDRESS: the host's lab address, its one DDS interface.
# PEER: every lab host's address or name (this one included): discovery is
# unicast, since a lab network without multicast is the common case.
# The template is deploy/lab/cyclonedds-lab.xml.in; what differs by role is
# the socket buffers and the writer history cache, sized for the largest
# samples the role sends and receives (docs/deploy.md, "Lab layout").
# PILCFD_LAB_SECURITY_XML, when set, names a file whose text (a <Security>
# element) takes the place of @SECURITY@.
# For a real lab: run it once per host and point CYCLONEDDS_URI there.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
die() { echo "dds-config.sh: $*" >&2; exit 2; }
[[ $# -ge 3 ]] || die "usage: dds-config.sh flight|cockpit|bridge|operator ADDRESS PEER..."
role="$1" address="$2"; shift 2
case "$role" in
    # RotorSources out (the sim), FlowSamples in; the monitor reads both.
    flight)   rcvbuf=4MB sndbuf=2MB whc=4MB ;;
    # RotorSources in, FlowSamples out.
    bridge)   rcvbuf=4MB sndbuf=2MB whc=4MB ;;
    # AircraftState in, PilotInput out: small samples at 60 Hz and more.
    cockpit)  rcvbuf=1MB sndbuf=1MB whc=1MB ;;
    # Everything in (the monitor), SimCommand out.
    operator) rcvbuf=4MB sndbuf=1MB whc=1MB ;;
    *) die "role '$role': allowed: flight, cockpit, bridge, operator" ;;
esac
peers=""
for p in "$@"; do peers+="        <Peer address=\"$p\"/>"$'\n'; done
security=""
if [[ -n "${PILCFD_LAB_SECURITY_XML:-}" ]]; then
    [[ -r "${PILCFD_LAB_SECURITY_XML}" ]] || die "PILCFD_LAB_SECURITY_XML: cannot read '${PILCFD_LAB_SECURITY_XML}'"
    security="$(cat "${PILCFD_LAB_SECURITY_XML}")"
fi
ADDRESS="$address" PEERS="$peers" ROLE="$role" SECURITY="$security" RCVBUF="$rcvbuf" SNDBUF="$sndbuf" WHC="$whc" \
    awk '{ gsub(/@ADDRESS@/, ENVIRON["ADDRESS"]); gsub(/@ROLE@/, ENVIRON["ROLE"]);
           gsub(/@RCVBUF@/, ENVIRON["RCVBUF"]); gsub(/@SNDBUF@/, ENVIRON["SNDBUF"]); gsub(/@WHC_HIGH@/, ENVIRON["WHC"]);
           if ($0 ~ /@PEERS@/) { printf "%s", ENVIRON["PEERS"]; next }
           if ($0 ~ /@SECURITY@/) { if (ENVIRON["SECURITY"] != "") print ENVIRON["SECURITY"]; next }
           print }' \
    "${HERE}/cyclonedds-lab.xml.in"
