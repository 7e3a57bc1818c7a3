# Runs inside the vcan VM (not a test: toolchain/bench.sh calls it): explorb-bench-can on vcan0.
set -eu
./explorb-bench-can --transport socketcan --interface vcan0 --seconds 10
