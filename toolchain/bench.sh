#!/usr/bin/env bash
# Benchmarks (not tests): builds and runs the explorb-bench-* programs (queues: medians of 3 runs).
#   toolchain/bench.sh [extra Google Benchmark arguments for the queue benchmark, e.g. --benchmark_filter=Spsc]
set -euo pipefail
cd "$(dirname "$0")/.."
toolchain/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
echo "== build/bin/explorb-bench-queues"
build/bin/explorb-bench-queues --benchmark_repetitions=3 --benchmark_report_aggregates_only=true "$@"
echo "== build/bin/explorb-bench-dds"
build/bin/explorb-bench-dds --seconds 10
echo "== explorb-bench-sim"
# The ray-cast sensors against their one-core goals (15 ms per Kinect RGB-D frame, 2 ms per scan);
# the AWS worlds' rows are skipped with an error when the worlds are missing.
build/bin/explorb-bench-sim
echo "== build/bin/explorb-bench-slam (7scenes-50)"
# The SLAM front end on one core against issue 6's budgets (tracking per frame, local BA per
# keyframe, memory after 1000 keyframes, allocations per frame), cv::ORB as the ORB part's peer;
# every row is skipped with a message when ../shared/data/rgbd/7scenes-50 is missing.
build/bin/explorb-bench-slam
echo "== build/bin/explorb-bench-dopt"
# D-optimality on one core against issue 8's goals (sparse >= 100x the dense log-det at 1,000
# vertices, <= 1 ms per candidate branch at 10,000); the dense baseline at 10,000 runs once
# (minutes: --no-dense-10000 skips it).
build/bin/explorb-bench-dopt
echo "== build/bin/explorb-bench-can (UDP, native)"
build/bin/explorb-bench-can --transport udp --seconds 10
echo "== build/bin/explorb-bench-can (SocketCAN vcan0 in the hil VM: emulated time)"
toolchain/vcan-vm.sh --timeout 120 -- tests/hil/bench.sh build/bin/explorb-bench-can
