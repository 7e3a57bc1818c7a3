#!/usr/bin/env bash
# explorb configures and starts explorb-sim's emulated drives over CAN on UDP at start-up, runs
# motor_control, and leaves them shut down when it exits; on two UDP ports free when it runs.
#   explorb_drives_sim.sh EXPLORB EXPLORB_SIM SCRATCH DOMAIN
set -u
explorb="$1" sim="$2" scratch="$3" domain="$4"
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$scratch"
read -r robot drives < <(python3 "$here/../../../toolchain/free_udp_ports.py" 2) || { echo "FAIL: no free UDP ports"; exit 1; }
config="$scratch/explorb-can-udp.yaml"
printf 'dds: {domain_id: %s}\ncan: {transport: udp, udp_local_port: %s, udp_remote_port: %s}\n' "$domain" "$robot" "$drives" >"$config"
echo "CAN over UDP: explorb on port $robot, the drives on $drives"
"$here/../dds/run_pair.sh" -- \
  "$sim" run --world procedural --domain "$domain" --can-udp "$drives" "$robot" --duration 120 --ready @READY@ -- \
  bash -c 'set -o pipefail; "$0" --config "$1" --self-check --duration 2 | tee "$2/explorb.out"' "$explorb" "$config" "$scratch" || exit 1
grep -q "CAN wheel drives (udp): drives 1 and 2 configured" "$scratch/explorb.out" || { echo "FAIL: drives not configured"; exit 1; }
echo "PASS"
