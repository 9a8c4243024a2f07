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
#   netns.sh netem HOST ARGS...   impair HOST's link, both directions (e.g. "delay 20ms 5ms",
#                                 "loss 5%", "loss gemodel 1% 30%"); "netem HOST off" clears it:
#                                 tc netem on a veth link, pilcfd-linkem's settings on an emulated one
#   netns.sh cut HOST | restore HOST   cut HOST's link / restore it (a veth link: its switch
#                                 port down / up; an emulated one: every frame dropped / none)
#   netns.sh emulated             the hosts whose link is emulated, one a line
#   netns.sh dds-config HOST      write HOST's Cyclone DDS config and print its path
#   netns.sh with CMD...          up, run CMD, down: the lab is torn down on every exit path
#
# Environment: PILCFD_LAB (default "pilcfd-lab"), the lab's name: the prefix of
# its namespaces, so two labs (two tests at once) never meet. Each lab has its
# own switch, so the same subnet (10.210.0.0/24) serves every lab.
# PILCFD_LAB_EMULATED (read by `up`): hosts whose link is carried by
# pilcfd-linkem (deploy/lab/linkem/) instead of a veth: a TAP lab0 in the
# host, a TAP t-HOST on the switch, the emulator between them, so delay,
# jitter, loss and cuts work on a kernel without sch_netem (tc netem then
# fails: "Specified qdisc kind is unknown"). PILCFD_LINKEM: the emulator
# (default: the release build's).
# Needs root (ip netns), iproute2 and util-linux (unshare).
set -euo pipefail

LAB="${PILCFD_LAB:-pilcfd-lab}"
HOSTS=(sim cockpit bridge node1 node2)
SUBNET="10.210.0"
STATE="/run/pilcfd-lab/${LAB}"
HERE="$(cd "$(dirname "$0")" && pwd)"
LINKEM="${PILCFD_LINKEM:-${HERE}/../../build/release/deploy/lab/linkem/pilcfd-linkem}"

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

# An emulated link's files: STATE/linkem-HOST.{pid,control,applied,stats,log}.
linkem_file() { echo "${STATE}/linkem-$1.$2"; }
is_emulated() { [[ -f "$(linkem_file "$1" pid)" ]]; }

# The emulator of HOST's link, if it is ours and runs: its pid.
linkem_pid() {
    local f pid; f="$(linkem_file "$1" pid)"
    [[ -f "$f" ]] || return 1
    pid="$(cat "$f")"
    [[ -r "/proc/${pid}/cmdline" ]] && tr '\0' ' ' < "/proc/${pid}/cmdline" | grep -q "pilcfd-linkem.*--dev-b t-$1 " \
        && echo "$pid"
}

stop_linkem() {
    local h="$1" pid i
    pid="$(linkem_pid "$h")" || return 0
    kill -TERM "$pid" 2>/dev/null || return 0
    for i in $(seq 50); do [[ -d "/proc/${pid}" ]] || return 0; sleep 0.05; done
    kill -KILL "$pid" 2>/dev/null || true
}

cmd_down() {
    local h
    for h in "${HOSTS[@]}"; do
        if is_emulated "$h"; then
            stop_linkem "$h"
            # The TAP devices are persistent: remove them with their namespaces.
            ip -n "$(ns_of "$h")" link del lab0 2>/dev/null || true
            ip -n "$(switch_ns)" link del "t-$h" 2>/dev/null || true
        fi
    done
    for h in "${HOSTS[@]}" switch; do
        ip netns del "${LAB}-${h}" 2>/dev/null || true
    done
    rm -rf "${STATE}"
}

# HOST's link through pilcfd-linkem: TAP lab0 in the host, TAP t-HOST on br0.
add_emulated_link() {
    local h="$1" ns="$2" sw="$3"
    ip -n "$ns" tuntap add dev lab0 mode tap
    ip -n "$sw" tuntap add dev "t-$h" mode tap
    ip -n "$sw" link set "t-$h" master br0
    ip -n "$sw" link set "t-$h" up
    : > "$(linkem_file "$h" control)"
    setsid "$LINKEM" --netns-a "$ns" --dev-a lab0 --netns-b "$sw" --dev-b "t-$h" \
        --control "$(linkem_file "$h" control)" --applied "$(linkem_file "$h" applied)" \
        --stats "$(linkem_file "$h" stats)" --seed "$(host_index "$h")" \
        < /dev/null > "$(linkem_file "$h" log)" 2>&1 &
    echo $! > "$(linkem_file "$h" pid)"
}

cmd_up() {
    lab_exists && die "lab '${LAB}' exists; run 'PILCFD_LAB=${LAB} $0 down' first"
    local e
    for e in ${PILCFD_LAB_EMULATED:-}; do host_index "$e" >/dev/null; done
    [[ -z "${PILCFD_LAB_EMULATED:-}" || -x "$LINKEM" ]] \
        || die "PILCFD_LAB_EMULATED: there is no link emulator at $LINKEM (build pilcfd-linkem or set PILCFD_LINKEM)"
    # Built half-way and then failed: leave nothing behind.
    trap 'cmd_down' ERR
    mkdir -p "${STATE}"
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
        if [[ " ${PILCFD_LAB_EMULATED:-} " == *" $h "* ]]; then
            add_emulated_link "$h" "$ns" "$sw"
        else
            ip link add lab0 netns "$ns" type veth peer name "v-$h" netns "$sw"
            ip -n "$sw" link set "v-$h" master br0
            ip -n "$sw" link set "v-$h" up
        fi
        ip -n "$ns" addr add "$(addr_of "$h")/24" dev lab0
        ip -n "$ns" link set lab0 up
    done
    trap - ERR
    # Wait until every link is up (veth carrier comes in milliseconds; a
    # TAP's once its emulator has opened it).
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

# An emulated link's settings: the impairment words (STATE/linkem-HOST.impair)
# and the cut (STATE/linkem-HOST.cut), written to its control file; then
# SIGHUP, and a wait until the emulator says it applied them.
apply_linkem() {
    local h="$1" words="" pid i
    [[ -f "$(linkem_file "$h" impair)" ]] && words="$(cat "$(linkem_file "$h" impair)")"
    [[ -f "$(linkem_file "$h" cut)" ]] && words="${words:+$words }cut"
    pid="$(linkem_pid "$h")" || die "host $h: its link emulator is not running (see $(linkem_file "$h" log))"
    rm -f "$(linkem_file "$h" applied)"
    echo "$words" > "$(linkem_file "$h" control).tmp"
    mv "$(linkem_file "$h" control).tmp" "$(linkem_file "$h" control)"
    kill -HUP "$pid"
    for i in $(seq 100); do
        if [[ -s "$(linkem_file "$h" applied)" ]]; then
            grep -q '^error' "$(linkem_file "$h" applied)" && die "host $h: $(cat "$(linkem_file "$h" applied)")"
            return 0
        fi
        sleep 0.02
    done
    die "host $h: the link emulator did not apply '$words' within 2 s"
}

# netem on both directions of HOST's link: on a veth, tc netem on the host
# side (egress from the host) and the switch side (egress towards the host);
# on an emulated link, the emulator's settings (both directions alike).
cmd_netem() {
    [[ $# -ge 2 ]] || die "netem HOST ARGS... | netem HOST off"
    local h="$1"; shift
    local ns sw; ns="$(ns_of "$h")"; sw="$(switch_ns)"
    if is_emulated "$h"; then
        if [[ "$1" == "off" ]]; then
            rm -f "$(linkem_file "$h" impair)"
        else
            "$LINKEM" --check "$@" >/dev/null || die "netem $h $*: refused (the words: delay D [J [distribution normal|uniform]], loss P%, loss gemodel P% [R% [1-H% [1-K%]]], off)"
            echo "$*" > "$(linkem_file "$h" impair)"
        fi
        apply_linkem "$h"
        return 0
    fi
    if [[ "$1" == "off" ]]; then
        tc -n "$ns" qdisc del dev lab0 root 2>/dev/null || true
        tc -n "$sw" qdisc del dev "v-$h" root 2>/dev/null || true
        return 0
    fi
    local err
    if ! err="$(tc -n "$ns" qdisc replace dev lab0 root netem "$@" 2>&1)"; then
        if grep -q "qdisc kind is unknown" <<<"$err"; then
            die "netem $h: this kernel has no sch_netem; emulate the link instead: bring the lab up with PILCFD_LAB_EMULATED=\"$h ...\""
        fi
        die "netem $h $*: $err"
    fi
    tc -n "$sw" qdisc replace dev "v-$h" root netem "$@"
}

cmd_cut() {
    if is_emulated "$1"; then : > "$(linkem_file "$1" cut)"; apply_linkem "$1"; return 0; fi
    ip -n "$(switch_ns)" link set "v-$1" down
}
cmd_restore() {
    if is_emulated "$1"; then rm -f "$(linkem_file "$1" cut)"; apply_linkem "$1"; return 0; fi
    ip -n "$(switch_ns)" link set "v-$1" up
}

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

[[ $# -ge 1 ]] || die "usage: netns.sh up|down|status|addr|hosts|exec|netem|cut|restore|emulated|dds-config|with ..."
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
    emulated) for h in "${HOSTS[@]}"; do if is_emulated "$h"; then echo "$h"; fi; done ;;
    dds-config) cmd_dds_config "$@" ;;
    with) cmd_with "$@" ;;
    *) die "unknown command '$sub'" ;;
esac
