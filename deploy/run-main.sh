#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and runs the main
# job: the most complete end-to-end case the product has. Today that is the
# DDS topology check: two processes exchange every topic over the embedded
# loopback configuration and the round-trip latencies are printed, against the
# raw Cyclone C API for a small and an 11,000-point sample.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cmake --preset release
cmake --build --preset release -j "$(nproc)"
echo
echo "== pilcfd main job: every topic between two processes over DDS (loopback) =="
./build/release/net/bench/pilcfd-net-bench
