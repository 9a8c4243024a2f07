#!/usr/bin/env bash
# DDS Security on a coupled run: the same lockstep scenario flown twice on loopback, plain
# and with DDS Security (the sim and the CFD bridge each with its own identity and grant,
# deploy/security/make-lab-ca.sh); checks that both fly the same (the sim's time history
# but its wall-clock column, the CFD's slices, the bridge's exchange counts) and prints the CPU seconds of each process
# of each run (summary.json's process_cpu_s) and their ratio.
#
#   bash bench/security_cost.sh [--scenario FILE] [--build DIR] [--ranks N] [--repeat N]
#
# Default scenario: scenarios/hover_ige_1R_smoke.toml (3 s, 150 exchanges). --repeat N
# (default 3) flies N plain / secure pairs, alternating, and prints each process's median. Exit 0 when the
# runs match, 1 when they differ or a run fails, 2 on a bad option.
set -euo pipefail

SRC="$(cd "$(dirname "$0")/.." && pwd)"
scenario="$SRC/scenarios/hover_ige_1R_smoke.toml"
build="$SRC/build/release"
ranks=2
repeat=3
while [[ $# -gt 0 ]]; do
    [[ "$1" != --* || $# -ge 2 ]] || { echo "security_cost.sh: $1 needs a value" >&2; exit 2; }
    case "$1" in
        --scenario) scenario="$2"; shift 2 ;;
        --build) build="$2"; shift 2 ;;
        --ranks) ranks="$2"; shift 2 ;;
        --repeat) repeat="$2"; shift 2 ;;
        *) echo "security_cost.sh: unknown option '$1' (--scenario FILE, --build DIR, --ranks N, --repeat N)" >&2; exit 2 ;;
    esac
done
[[ -r "$scenario" ]] || { echo "security_cost.sh: --scenario $scenario: cannot read the file" >&2; exit 2; }
for v in "ranks=$ranks" "repeat=$repeat"; do
    if ! [[ "${v#*=}" =~ ^[0-9]+$ ]] || [[ "${v#*=}" -lt 1 ]]; then
        echo "security_cost.sh: --${v%%=*} '${v#*=}': an integer >= 1" >&2; exit 2
    fi
done
launcher="$build/sim_server/launcher/pilcfd"
bridge="$build/cfd_cluster/pilcfd-cfd-bridge"
solver="$build/cfd_cluster/pilcfd-cfd-solver"
for f in "$launcher" "$bridge" "$solver"; do
    [[ -x "$f" ]] || { echo "security_cost.sh: $f not built (cmake --build --preset release)" >&2; exit 2; }
done

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
PILCFD_DDS_DOMAIN=$(( 1 + $$ % 200 ))
export PILCFD_DDS_DOMAIN
work="$(mktemp -d /tmp/pilcfd-security-cost.XXXXXX)"
trap '[[ -n "${KEEP:-}" ]] && echo "kept $work" || rm -rf "$work"' EXIT

"$SRC/deploy/security/make-lab-ca.sh" "$work/ca" --days 1 --roles sim,bridge > /dev/null
# Each role's configuration: the loopback one with the role's <Security> element in its Domain.
for role in sim bridge; do
    awk -v frag="$work/ca/security-$role.xml" \
        '/<\/Domain>/ { while ((getline line < frag) > 0) print line } { print }' \
        "$SRC/deploy/cyclonedds/loopback.xml" > "$work/$role.xml"
done
# The CFD side with the bridge's configuration: the launcher appends --case FILE --out DIR
# and, after a warm start, the solver's --restart-from CHECKPOINT.
cat > "$work/cfd-secure.sh" <<EOF
#!/usr/bin/env bash
common=("\$1" "\$2" "\$3" "\$4"); shift 4
exec env CYCLONEDDS_URI="file://$work/bridge.xml" mpirun --oversubscribe -np 1 "$bridge" "\${common[@]}" : \\
    -np $ranks "$solver" "\${common[@]}" "\$@"
EOF
chmod +x "$work/cfd-secure.sh"

run() {  # name, then launcher options
    local name="$1"; shift
    if ! "$launcher" run "$scenario" --out "$work/$name" --no-plots --ranks "$ranks" "$@" > "$work/$name.log" 2>&1; then
        echo "security_cost.sh: the $name run failed; its log:" >&2
        tail -20 "$work/$name.log" >&2
        exit 1
    fi
}
for k in $(seq "$repeat"); do
    echo "pair $k of $repeat: plain, secure ..."
    (unset CYCLONEDDS_URI; run "plain$k")
    CYCLONEDDS_URI="file://$work/sim.xml" run "secure$k" --cfd-command "$work/cfd-secure.sh"
done

/usr/bin/python3 - "$work" "$repeat" <<'EOF'
import csv, json, statistics, sys, filecmp, pathlib
work, repeat = pathlib.Path(sys.argv[1]), int(sys.argv[2])
plain, secure = work / "plain1", work / "secure1"
same = True
# The time history without its one wall-clock column (step_wall_s).
def history(d):
    rows = list(csv.reader(open(d / "timeseries.csv")))
    keep = [i for i, name in enumerate(rows[0]) if name != "step_wall_s"]
    return [[r[i] for i in keep] for r in rows]
ha, hb = history(plain), history(secure)
ok = ha == hb
print(f"timeseries.csv ({len(ha) - 1} rows, all but step_wall_s): {'identical' if ok else 'DIFFERENT'}")
same &= ok
slices = sorted(p.relative_to(plain) for p in (plain / "cfd" / "slices").glob("*"))
ok = bool(slices) and all(filecmp.cmp(plain / s, secure / s, shallow=False) for s in slices)
print(f"cfd/slices ({len(slices)} files): {'identical' if ok else 'DIFFERENT'}")
same &= ok
ja, jb = (json.loads((d / "summary.json").read_text()) for d in (plain, secure))
for key in ("exchanges", "flow_status_counts"):
    va, vb = ja["cfd_bridge"].get(key), jb["cfd_bridge"].get(key)
    print(f"cfd_bridge.{key}: plain {va}, secure {vb}")
    same &= va == vb
for k in range(2, repeat + 1):
    ok = history(work / f"plain{k}") == ha and history(work / f"secure{k}") == ha
    print(f"pair {k}: time histories {'identical to pair 1' if ok else 'DIFFERENT from pair 1'}")
    same &= ok
def median_cpu(name):
    runs = [json.loads((work / f"{name}{k}" / "summary.json").read_text()).get("process_cpu_s", {})
            for k in range(1, repeat + 1)]
    return {p: statistics.median(r[p] for r in runs if p in r) for p in set().union(*runs)}
ca, cb = median_cpu("plain"), median_cpu("secure")
sim_s = ja.get("timeseries", {}).get("last_t_s")
print(f"CPU seconds per process, median of {repeat} ({sim_s} s simulated; the machine's load disturbs them:"
      " the solver ranks use no DDS, their ratio shows the noise):")
print(f"  {'process':28s} {'plain':>8s} {'secure':>8s} {'ratio':>6s}")
for k in sorted(set(ca) | set(cb)):
    a, b = ca.get(k), cb.get(k)
    r = f"{b / a:6.2f}" if isinstance(a, (int, float)) and isinstance(b, (int, float)) and a > 0 else "     -"
    f = lambda v: f"{v:8.2f}" if isinstance(v, (int, float)) else f"{'-':>8s}"
    print(f"  {k:28s} {f(a)} {f(b)} {r}")
sys.exit(0 if same else 1)
EOF
