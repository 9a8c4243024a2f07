#!/usr/bin/env bash
# Clocks across hosts in the namespace lab (deploy/lab/netns.sh): the monitor
# in the sim host, pilcfd-cockpit in the cockpit host with its clock shifted
# by PILCFD_CLOCK_OFFSET_NS, DDS between them over the lab's unicast config.
# The hosts share this machine's kernel, so the true offset of the cockpit's
# clock is exactly the injected one: the monitor's estimate (monitor.json
# clock_offset_ms) must hold it within its stated uncertainty, and that
# uncertainty must be small enough to be useful (under 5 ms).
#
#   clock_lab_test.sh PILCFD_MONITOR PILCFD_COCKPIT [OFFSET_NS]
#
# Exit 0: passed; 1: failed; 77: skipped (ip netns not permitted here).
# The lab is torn down on every exit path.
set -euo pipefail

monitor="$1"
cockpit="$2"
offset_ns="${3:-1234567891}"
here="$(cd "$(dirname "$0")" && pwd)"
netns="${here}/../../deploy/lab/netns.sh"

if ! ip netns add "pilcfd-clock-probe-$$" 2>/dev/null; then
    echo "SKIP: ip netns is not permitted here (needs root)"
    exit 77
fi
ip netns del "pilcfd-clock-probe-$$"

export PILCFD_LAB="i19clock-$$"
work="$(mktemp -d)"
pids=()
cleanup() {
    local p
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
    "$netns" down
    rm -rf "$work"
}
trap cleanup EXIT
"$netns" up

sim_cfg="$("$netns" dds-config sim)"
cockpit_cfg="$("$netns" dds-config cockpit)"

CYCLONEDDS_URI="file://${cockpit_cfg}" PILCFD_CLOCK_OFFSET_NS="${offset_ns}" \
    "$netns" exec cockpit "$cockpit" --duration-s 20 >"${work}/cockpit.log" 2>&1 &
pids+=($!)
# 8 s of probes (4 a second): the 32-exchange window fills.
CYCLONEDDS_URI="file://${sim_cfg}" \
    "$netns" exec sim "$monitor" --quiet --duration-s 8 --json-summary "${work}/monitor.json" \
    >"${work}/monitor.log" 2>&1 || { cat "${work}/monitor.log"; exit 1; }

/usr/bin/python3 - "${work}/monitor.json" "${PILCFD_LAB}-cockpit" "${offset_ns}" <<'PY' || { cat "${work}/cockpit.log"; exit 1; }
import json, sys
summary, host, offset_ns = sys.argv[1], sys.argv[2], int(sys.argv[3])
offsets = json.load(open(summary))["clock_offset_ms"]
if host not in offsets:
    sys.exit(f"FAIL: no clock_offset_ms for host {host}: {json.dumps(offsets)}")
e = offsets[host]
injected_ms = offset_ns * 1e-6
error_ms = e["offset"] - injected_ms
p = e["processes"]["pilcfd-cockpit"]
print(f"host {host}: injected {injected_ms:.6f} ms, estimated {e['offset']:.6f} ms, "
      f"error {error_ms * 1e3:+.1f} us, uncertainty {e['uncertainty'] * 1e3:.1f} us "
      f"(best delay {e['delay'] * 1e3:.1f} us, spread {p['spread'] * 1e3:.1f} us, {p['exchanges']} exchanges)")
if abs(error_ms) > e["uncertainty"]:
    sys.exit("FAIL: the injected offset is outside the estimate's uncertainty")
if e["uncertainty"] >= 5.0:
    sys.exit("FAIL: uncertainty of 5 ms or more: not a useful estimate")
if p["exchanges"] < 16:
    sys.exit(f"FAIL: only {p['exchanges']} exchanges in 8 s (4 probes a second expected)")
PY
echo "PASS"
