#!/usr/bin/env bash
# The main job (README): installs what is missing, builds, and runs the onboard binary's start-up
# self-check with the shipped configuration. Later issues make this the simulated exploration.
#
#   toolchain/run.sh [extra explorb arguments, e.g. --duration 10]
set -euo pipefail
cd "$(dirname "$0")/.."
toolchain/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target explorb
exec build/bin/explorb --config firmware_app/config/explorb.yaml --self-check "$@"
