#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and runs the main
# job: the most complete end-to-end case the product has. Today:
#   1. the uncoupled autopilot scenarios (hover with a gust, acceleration to
#      10 kt, approach to a deck) flown by pilcfd-sim, with the summary printed
#      and the plots written to runs/main/;
#   2. the CFD solver alone on 2 MPI ranks: the 16,000 lb uniform disk in hover
#      out of ground effect on the 373,248-cell benchmark grid for 10 s of
#      simulated time (the final velocity slice in runs/main/cfd_hover_oge/),
#      wall time per step, real-time factor and disk inflow against momentum
#      theory printed;
#   3. the DDS topology check: two processes exchange every topic over the
#      embedded loopback configuration, round-trip latencies printed against
#      the raw Cyclone C API.
# The coupled scenario (CFD inflow) replaces step 1 when the coupling lands.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cmake --preset release
cmake --build --preset release -j "$(nproc)"
echo
echo "== pilcfd main job (1/3): uncoupled autopilot scenarios -> runs/main/ =="
./build/release/sim_server/app/pilcfd-sim run scenarios/hover_hold.toml scenarios/accel_10kt.toml \
  scenarios/approach.toml --out runs/main --plots
echo
echo "== pilcfd main job (2/3): CFD, hover out of ground effect, 2 MPI ranks -> runs/main/cfd_hover_oge/ =="
mpiexec --allow-run-as-root --oversubscribe -n 2 ./build/release/cfd_cluster/pilcfd-cfd-solver \
  --case scenarios/cfd_hover_oge_4ft.toml --out runs/main/cfd_hover_oge
echo
echo "== pilcfd main job (3/3): every topic between two processes over DDS (loopback) =="
./build/release/net/bench/pilcfd-net-bench
