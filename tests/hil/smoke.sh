# Runs inside the vcan VM (toolchain/vcan-vm.sh, /bin/sh is busybox ash), cwd /hil, vcan0 up.
# 1. hil_can_smoke: a raw CAN socket sends frames on vcan0 and receives them back (own messages).
# 2. can-utils: `candump -n 1 vcan0` captures what `cansend vcan0 123#DEADBEEF` sends.
set -eu

echo "== hil_can_smoke vcan0"
./hil_can_smoke vcan0

echo "== cansend vcan0 123#DEADBEEF -> candump -n 1 vcan0"
candump -n 1 vcan0 >/tmp/candump.txt 2>&1 &
dump=$!
# candump binds asynchronously: resend until it has captured a frame (it exits after one).
tries=0
while kill -0 "$dump" 2>/dev/null; do
  if [ "$tries" -ge 50 ]; then
    kill "$dump" 2>/dev/null || true
    echo "FAIL: candump captured nothing in 50 tries"
    cat /tmp/candump.txt
    exit 1
  fi
  cansend vcan0 123#DEADBEEF
  tries=$((tries + 1))
  sleep 0.1
done
wait "$dump" || { echo "FAIL: candump exited $?"; cat /tmp/candump.txt; exit 1; }
cat /tmp/candump.txt
if grep -Eq '^ *vcan0 +123 +\[4\] +DE AD BE EF *$' /tmp/candump.txt; then
  echo "can-utils: candump saw the frame cansend sent (after $tries send(s))"
else
  echo "FAIL: candump output is not 'vcan0  123   [4]  DE AD BE EF'"
  exit 1
fi
