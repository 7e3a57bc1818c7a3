#!/usr/bin/env bash
# The main job (README): installs what is missing, builds, and runs one simulated mission: the
# robot (explorb) maps the world live while it drives the world's route, against the simulator
# (explorb-sim), and leaves a run folder under runs/ (toolchain/mission.sh says what is in it).
#
#   toolchain/run.sh [house|bookstore|procedural] [mission options: toolchain/mission.sh --help]
#   toolchain/run.sh self-check [explorb arguments, e.g. --duration 10]   # the start-up self-check only
set -euo pipefail
cd "$(dirname "$0")/.."
toolchain/install-deps.sh
cmake --preset release >/dev/null
if [[ "${1:-}" == self-check ]]; then
  shift
  cmake --build --preset release --target explorb
  exec build/bin/explorb --config firmware_app/config/explorb.yaml --self-check "$@"
fi
cmake --build --preset release --target explorb explorb-sim explorb-gs explorb-report
exec toolchain/mission.sh "$@"
