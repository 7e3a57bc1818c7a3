#!/usr/bin/env bash
# Installs every Debian 12 package that building, testing and running explorb-rt need.
# Idempotent: when everything is present it only checks (well under a second) and installs nothing.
# Prints the packages it installs. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  # build (clang: the fuzz preset, libFuzzer)
  build-essential cmake ninja-build pkg-config git clang-format python3 clang
  # libraries of the onboard binary and the simulator (libcli11-dev: every program's command line)
  libeigen3-dev libopencv-dev liboctomap-dev libsuitesparse-dev
  cyclonedds-dev cyclonedds-tools libembree-dev libassimp-dev libtinyxml2-dev libyaml-cpp-dev nlohmann-json3-dev
  libcli11-dev
  # tests and benchmarks (moodycamel queues are the benchmark's peer)
  libgtest-dev libgmock-dev libbenchmark-dev libreaderwriterqueue-dev libconcurrentqueue-dev
  # vcan hardware-in-the-loop VM and CAN witnesses
  qemu-system-x86 busybox-static cpio xz-utils can-utils
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null | grep -qx installed; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
