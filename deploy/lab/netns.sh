#!/usr/bin/env bash
# A lab of five hosts on this machine, in network namespaces: sim, cockpit,
# bridge, node1 and node2, each with one interface (lab0) on a private
# Ethernet bridge that lives in a sixth namespace (the switch). Nothing is
# attached to the root namespace, so no lab traffic leaves the namespaces.
#
#   netns.sh up                   create the lab (fails if it exists: run down first)
#   netns.sh down                 remove it (idempotent; also what a trap calls)
#   netns.sh status               list the lab's namespaces and addresses
#   netns.sh addr HOST            the host's lab address
#   netns.sh hosts                "HOST ADDRESS" lines, one per host
#   netns.sh exec HOST CMD...     run CMD in HOST's namespace with its own
#                                 hostname (PREFIX-HOST, a UTS namespace), so
#                                 Open MPI sees five nodes
#   netns.sh netem HOST ARGS...   tc netem on HOST's link, both directions
#                                 (e.g. "delay 20ms 5ms", "loss 5%"); "netem HOST off" clears it
#   netns.sh cut HOST | restore HOST   take HOST's link down / up at the switch
#   netns.sh dds-config HOST      write HOST's Cyclone DDS config and print its path
#   netns.sh with CMD...          up, run CMD, down: the lab is torn down on every exit path
#
# Environment: PILCFD_LAB (default "pilcfd-lab"), the lab's name: the prefix of
# its namespaces, so two labs (two tests at once) never meet. Each lab has its
# own switch, so the same subnet (10.210.0.0/24) serves every lab.
# Needs root (ip netns), iproute2 and util-linux (unshare).
set -euo pipefail

LAB="${PILCFD_LAB:-pilcfd-lab}"
HOSTS=(sim cockpit bridge node1 node2)
SUBNET="10.210.0"
STATE="/run/pilcfd-lab/${LAB}"
HERE="$(cd "$(dirname "$0")" && pwd)"

die() { echo "netns.sh: $*" >&2; exit 2; }

host_index() {
    local i
    for i in "${!HOSTS[@]}"; do
        if [[ "${HOSTS[$i]}" == "$1" ]]; then echo $((i + 1)); return 0; fi
    done
    die "unknown host '$1' (hosts: ${HOSTS[*]})"
}
addr_of() { echo "${SUBNET}.$(host_index "$1")"; }
ns_of() { host_index "$1" >/dev/null; echo "${LAB}-$1"; }
switch_ns() { echo "${LAB}-switch"; }

lab_exists() { ip netns list | awk '{print $1}' | grep -qx "$(switch_ns)"; }

cmd_down() {
    local h
    for h in "${HOSTS[@]}" switch; do
        ip netns del "${LAB}-${h}" 2>/dev/null || true
    done
    rm -rf "${STATE}"
}

cmd_up() {
    lab_exists && die "lab '${LAB}' exists; run 'PILCFD_LAB=${LAB} $0 down' first"
    # Built half-way and then failed: leave nothing behind.
    trap 'cmd_down' ERR
    local sw; sw="$(switch_ns)"
    ip netns add "$sw"
    ip -n "$sw" link set lo up
    ip -n "$sw" link add br0 type bridge
    ip -n "$sw" link set br0 up
    local h ns
    for h in "${HOSTS[@]}"; do
        ns="$(ns_of "$h")"
        ip netns add "$ns"
        ip -n "$ns" link set lo up
        ip link add lab0 netns "$ns" type veth peer name "v-$h" netns "$sw"
        ip -n "$sw" link set "v-$h" master br0
        ip -n "$sw" link set "v-$h" up
        ip -n "$ns" addr add "$(addr_of "$h")/24" dev lab0
        ip -n "$ns" link set lab0 up
    done
    mkdir -p "${STATE}"
    trap - ERR
    # Wait until every link is up (veth carrier comes in milliseconds).
    local tries
    for h in "${HOSTS[@]}"; do
        for tries in $(seq 50); do
            ip -n "$(ns_of "$h")" -o link show lab0 | grep -q 'state UP' && break
            sleep 0.1
        done
        ip -n "$(ns_of "$h")" -o link show lab0 | grep -q 'state UP' \
            || { cmd_down; die "host $h: link lab0 not up"; }
    done
}

cmd_status() {
    lab_exists || { echo "lab '${LAB}': not up"; return 1; }
    local h
    for h in "${HOSTS[@]}"; do
        printf '%-8s %-14s %s\n' "$h" "$(addr_of "$h")" "$(ns_of "$h")"
    done
}

cmd_exec() {
    [[ $# -ge 2 ]] || die "exec HOST CMD..."
    local h="$1"; shift
    local ns; ns="$(ns_of "$h")"
    exec ip netns exec "$ns" unshare --uts sh -c 'hostname "$0" && exec "$@"' "$ns" "$@"
}

# netem on both directions of HOST's link: the host side of the veth (egress
# from the host) and the switch side (egress towards the host).
cmd_netem() {
    [[ $# -ge 2 ]] || die "netem HOST ARGS... | netem HOST off"
    local h="$1"; shift
    local ns sw; ns="$(ns_of "$h")"; sw="$(switch_ns)"
    if [[ "$1" == "off" ]]; then
        tc -n "$ns" qdisc del dev lab0 root 2>/dev/null || true
        tc -n "$sw" qdisc del dev "v-$h" root 2>/dev/null || true
        return 0
    fi
    tc -n "$ns" qdisc replace dev lab0 root netem "$@"
    tc -n "$sw" qdisc replace dev "v-$h" root netem "$@"
}

cmd_cut() { ip -n "$(switch_ns)" link set "v-$1" down; }
cmd_restore() { ip -n "$(switch_ns)" link set "v-$1" up; }

# The host's Cyclone DDS configuration (deploy/lab/dds-config.sh, by the
# host's role): its lab address as the one interface, no multicast, every
# lab host as a unicast peer. PILCFD_LAB_SECURITY_XML, when set, names a file
# whose text (a <Security> element, deploy/security/) takes the place of
# @SECURITY@; unset: none.
cmd_dds_config() {
    [[ $# -eq 1 ]] || die "dds-config HOST"
    local h="$1" role p peers=()
    case "$h" in
        sim) role=flight ;;
        cockpit) role=cockpit ;;
        *) host_index "$h" >/dev/null; role=bridge ;;  # the bridge and the cluster nodes
    esac
    for p in "${HOSTS[@]}"; do peers+=("$(addr_of "$p")"); done
    mkdir -p "${STATE}"
    local out="${STATE}/cyclonedds-${h}.xml"
    local tmp="${out}.tmp"
    "${HERE}/dds-config.sh" "$role" "$(addr_of "$h")" "${peers[@]}" > "$tmp" || { rm -f "$tmp"; exit 2; }
    mv "$tmp" "$out"
    echo "$out"
}

cmd_with() {
    [[ $# -ge 1 ]] || die "with CMD..."
    cmd_up
    trap 'cmd_down' EXIT INT TERM
    "$@"
}

[[ $# -ge 1 ]] || die "usage: netns.sh up|down|status|addr|hosts|exec|netem|cut|restore|dds-config|with ..."
sub="$1"; shift
case "$sub" in
    up) cmd_up ;;
    down) cmd_down ;;
    status) cmd_status ;;
    addr) [[ $# -eq 1 ]] || die "addr HOST"; addr_of "$1" ;;
    hosts) for h in "${HOSTS[@]}"; do echo "$h $(addr_of "$h")"; done ;;
    exec) cmd_exec "$@" ;;
    netem) cmd_netem "$@" ;;
    cut) [[ $# -eq 1 ]] || die "cut HOST"; host_index "$1" >/dev/null; cmd_cut "$1" ;;
    restore) [[ $# -eq 1 ]] || die "restore HOST"; host_index "$1" >/dev/null; cmd_restore "$1" ;;
    dds-config) cmd_dds_config "$@" ;;
    with) cmd_with "$@" ;;
    *) die "unknown command '$sub'" ;;
esac
