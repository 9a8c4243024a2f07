#!/usr/bin/env bash
# The interop profile across lab hosts (docs/deploy.md "Foreign DDS readers"):
# in a namespace lab of its own, pilcfd-sim flies SCENARIO on host `sim`
# (Cyclone, the host's lab configuration) with --interop-rate-hz RATE, and
# pilcfd-fastdds-echo (Fast DDS) reads the mirror on host `cockpit`, its
# peer the sim's address. The tool's JSON lines and the sim's run folder go
# into OUT_DIR; the last line printed is the tool's summary. The lab is torn
# down on every exit path (netns.sh with).
#
#   PILCFD_LAB=name bash deploy/lab/foreign_reader.sh BUILD_DIR SCENARIO OUT_DIR [RATE] [PACE]
#
# Exit status: the sim's when it failed, else the tool's (0: it ended on
# SIGTERM after the run), 2 for a bad command line.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [[ $# -lt 3 || $# -gt 5 ]]; then
  echo "usage: foreign_reader.sh BUILD_DIR SCENARIO OUT_DIR [RATE_HZ (default 10)] [PACE (default realtime)]" >&2
  exit 2
fi
build="$(cd "$1" && pwd)"
scenario="$(realpath "$2")"
out="$3"
rate="${4:-10}"
pace="${5:-realtime}"
[[ -x "$build/net/fastdds/pilcfd-fastdds-echo" ]] || { echo "foreign_reader.sh: $build/net/fastdds/pilcfd-fastdds-echo is not built" >&2; exit 2; }
[[ -x "$build/sim_server/app/pilcfd-sim" ]] || { echo "foreign_reader.sh: $build/sim_server/app/pilcfd-sim is not built" >&2; exit 2; }
[[ -r "$scenario" ]] || { echo "foreign_reader.sh: cannot read the scenario $2" >&2; exit 2; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"

if [[ "${FOREIGN_READER_IN_LAB:-}" != 1 ]]; then
  FOREIGN_READER_IN_LAB=1 exec bash "$here/netns.sh" with bash "${BASH_SOURCE[0]}" "$@"
fi

lab="$here/netns.sh"
sim_config="$(bash "$lab" dds-config sim)"
bash "$lab" exec cockpit "$build/net/fastdds/pilcfd-fastdds-echo" --interface "$(bash "$lab" addr cockpit)" \
  --peer "$(bash "$lab" addr sim)" --timeout-s 600 --out "$out/echo.jsonl" >"$out/echo.out" 2>"$out/echo.err" &
tool=$!
trap 'kill -TERM "$tool" 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  grep -q '^ready$' "$out/echo.out" 2>/dev/null && break
  sleep 0.1
done
sim_rc=0
CYCLONEDDS_URI="file://$sim_config" bash "$lab" exec sim "$build/sim_server/app/pilcfd-sim" run "$scenario" \
  --out "$out/run" --overwrite --pace "$pace" --interop-rate-hz "$rate" --progress none >"$out/sim.out" 2>&1 || sim_rc=$?
sleep 1  # the last samples reach the tool
kill -TERM "$tool"
tool_rc=0
wait "$tool" || tool_rc=$?
trap - EXIT
cat "$out/echo.err"
if [[ $sim_rc -ne 0 ]]; then
  echo "foreign_reader.sh: pilcfd-sim failed ($sim_rc):" >&2
  cat "$out/sim.out" >&2
  exit "$sim_rc"
fi
exit "$tool_rc"
