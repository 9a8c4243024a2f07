#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and runs the
# main job: the most complete end-to-end case the product has. Today that is
# the coupled hover in ground effect, scenarios/hover_ige_1R.toml: the
# UH-60A flight model (pilcfd-sim, NLDI position hold) two-way coupled to the
# live CFD (mpirun -np 1 pilcfd-cfd-bridge : -np 2 pilcfd-cfd-solver, 163,840
# cells, 4 ft core, the ground a no-slip grid face), every 0.02 s, over DDS on
# loopback, with pilcfd-monitor watching: 4 s of freeze while the wake
# develops, then 16 s of free flight. `pilcfd run` prints the summary, the
# CPU seconds of every process and the monitor's figures, and leaves
# runs/main/hover_ige_1R/ (timeseries.csv, summary.json, monitor.json, PNG
# plots, the CFD's log and slices under cfd/).
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cmake --preset release
cmake --build --preset release -j "$(nproc)"
echo
echo "== pilcfd main job: coupled hover in ground effect (rotor 1.22 R) -> runs/main/hover_ige_1R/ =="
# --overwrite: each main job replaces the previous one in its own folder.
./build/release/sim_server/launcher/pilcfd run scenarios/hover_ige_1R.toml --out runs/main/hover_ige_1R --monitor --overwrite
