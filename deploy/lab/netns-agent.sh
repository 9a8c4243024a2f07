#!/usr/bin/env bash
# The namespace lab's remote agent: what ssh is to a real lab. Open MPI's
# rsh launcher (--mca plm_rsh_agent) and `pilcfd run --hosts` call it as
#   netns-agent.sh HOST WORD...
# HOST is a lab host's name (sim, bridge, node1, ...) or its lab address
# (10.210.0.4); the WORDs are joined with spaces and run by sh inside that
# host's namespace, exactly as ssh hands its words to the remote shell, so a
# command line quoted for ssh works here unchanged. The agent execs into
# the command (ip netns exec, unshare and sh all exec): its process id is
# the command's, so a signal sent to the agent reaches the command itself.
# Environment: PILCFD_LAB, the lab's name (deploy/lab/netns.sh).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
[[ $# -ge 2 ]] || { echo "netns-agent.sh: usage: netns-agent.sh HOST COMMAND..." >&2; exit 255; }
target="$1"; shift
host=""
while read -r name address; do
    if [[ "$target" == "$name" || "$target" == "$address" ]]; then host="$name"; fi
done < <("${HERE}/netns.sh" hosts)
# Exit status 255, as ssh's when it cannot reach the host.
[[ -n "$host" ]] || { echo "netns-agent.sh: '$target' is not a host of lab '${PILCFD_LAB:-pilcfd-lab}'" >&2; exit 255; }
exec "${HERE}/netns.sh" exec "$host" sh -c "$*"
