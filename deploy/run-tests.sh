#!/usr/bin/env bash
# Installs what is missing, builds the release configuration and runs the
# whole test suite (unit, functional and regression tiers). This is what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
# mpirun as root (CI and the dev machines run as root) must be allowed explicitly.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cmake --preset release
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)"
