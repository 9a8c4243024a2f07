#!/usr/bin/env bash
# CFD benchmark (bench, not CI): pilcfd-cfd-solver --bench --json on
# scenarios/bench_hover_4ft.toml (373,248 cells, dt 0.02 s) with 1 and 2 MPI
# ranks, one after the other; prints each JSON result and a summary table.
# The JSON files land in WORK (default build/bench/).
#
#   bash bench/cfd_bench.sh [--steps N] [--ranks "1 2"] [--solver PATH] [--work DIR] [--case TOML]
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
STEPS=100
RANKS="1 2"
SOLVER="build/release/cfd_cluster/pilcfd-cfd-solver"
WORK="build/bench"
CASE="scenarios/bench_hover_4ft.toml"

die() { echo "cfd_bench.sh: error: $*" >&2; exit 1; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) STEPS="${2:?}"; shift 2 ;;
    --ranks) RANKS="${2:?}"; shift 2 ;;
    --solver) SOLVER="${2:?}"; shift 2 ;;
    --work) WORK="${2:?}"; shift 2 ;;
    --case) CASE="${2:?}"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
cd "$REPO"
[[ "$STEPS" =~ ^[0-9]+$ && "$STEPS" -ge 10 ]] || die "--steps must be an integer >= 10 (the first steps are warm-up)"
[[ -x "$SOLVER" ]] || die "$SOLVER not found: build first (cmake --preset release && cmake --build --preset release)"
[[ -f "$CASE" ]] || die "$CASE not found"
mkdir -p "$WORK"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

files=()
for n in $RANKS; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "--ranks: '$n' is not a rank count"
  out="$WORK/cfd_bench_${n}rank.json"
  tmp="$out.tmp"
  if ! mpiexec --allow-run-as-root --oversubscribe -n "$n" "$SOLVER" --case "$CASE" --bench --json --steps "$STEPS" \
      >"$tmp" 2>"$WORK/cfd_bench_${n}rank.log"; then
    tail -20 "$WORK/cfd_bench_${n}rank.log" >&2
    rm -f "$tmp"
    die "the solver failed on $n rank(s)"
  fi
  # The JSON is everything from the first '{' (MPI may print before it).
  /usr/bin/python3 -c 'import json,sys; t=open(sys.argv[1]).read(); json.dump(json.loads(t[t.index("{"):]), open(sys.argv[2], "w"), indent=1)' "$tmp" "$out"
  rm -f "$tmp"
  cat "$out"
  echo
  files+=("$out")
done

/usr/bin/python3 - "${files[@]}" <<'EOF'
import json, sys
rows = [json.load(open(f)) for f in sys.argv[1:]]
print("ranks  cells    dt_s  s/step p50  s/step p95  cell-updates/s  RTF    conv  poisson  halo  sources  sampling  RSS MB")
for j in rows:
    s = j["share"]
    print(f"{j['ranks']:>5}  {j['cells']:>7}  {j['dt_s']:.2f}  {j['wall_s_per_step_p50']:>10.4f}  {j['wall_s_per_step_p95']:>10.4f}"
          f"  {j['cell_updates_per_s']:>14.3e}  {j['real_time_factor']:.3f}  {s['convection']:.2f}  {s['poisson']:>7.2f}"
          f"  {s['halo']:.2f}  {s['sources']:>7.3f}  {s['sampling']:>8.3f}  {j['peak_rss_mb']:>6.0f}")
print("(shares: fraction of the timed wall time per phase; halo time is spent inside the convection and Poisson phases)")
EOF
