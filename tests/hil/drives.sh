# Runs inside the vcan VM: the wheel-drive control path on a real vcan0 (can_scenarios: the
# master's own code against two emulated CiA 402 drives), with candump as an outside witness of
# the start-up sequence and the SYNC rate, then 10 s under cangen's random traffic.
set -eu

echo "== scenarios on vcan0, candump recording"
candump -L vcan0 >/tmp/bus.log 2>&1 &
dump=$!
sleep 0.2
./can_scenarios --transport socketcan --interface vcan0
kill "$dump"; wait "$dump" 2>/dev/null || true
echo "candump recorded $(wc -l </tmp/bus.log) frames"

# The start-up order on the wire: SDO to both drives, then NMT start, then the enable sequence
# (controlwords 0x0006, 0x0007, 0x000F in RPDO1 to drive 1).
first() { grep -n -m1 "$1" /tmp/bus.log | cut -d: -f1; }
sdo=$(first ' 601#'); nmt=$(first ' 000#0101'); shut=$(first ' 201#0600'); on=$(first ' 201#0700'); en=$(first ' 201#0F00')
echo "first lines: SDO $sdo, NMT start $nmt, shutdown $shut, switch on $on, enable $en"
[ -n "$sdo" ] && [ -n "$nmt" ] && [ -n "$shut" ] && [ -n "$on" ] && [ -n "$en" ] &&
  [ "$sdo" -lt "$nmt" ] && [ "$nmt" -lt "$shut" ] && [ "$shut" -lt "$on" ] && [ "$on" -lt "$en" ] ||
  { echo "FAIL: the start-up sequence is not SDO, NMT start, 0x06, 0x07, 0x0F"; exit 1; }
echo "ok   start-up on the wire: SDO configuration, NMT start, enable sequence 0x06 -> 0x07 -> 0x0F"

# SYNC intervals as candump timestamped them (emulated time: TCG).
grep ' 080#$' /tmp/bus.log | sed 's/^(\([0-9.]*\)).*/\1/' | awk '
  NR > 1 { d = $1 - prev; n++; sum += d; if (d > max) max = d }
  { prev = $1 }
  END { mean = sum / n; printf "SYNC: %d intervals, mean %.2f ms (%.1f Hz), max %.2f ms\n", n, 1000 * mean, 1 / mean, 1000 * max;
        if (n < 300 || mean < 0.0098 || mean > 0.0102) { print "FAIL: SYNC not at 100 Hz within 2 %"; exit 1 } }'
echo "ok   SYNC at 100 Hz within 2 % on the wire"

echo "== 10 s of random traffic (cangen) while the base drives"
cangen vcan0 -g 1 -I r -L r -D r >/dev/null 2>&1 &
gen=$!
./can_scenarios --transport socketcan --interface vcan0 --soak 10
kill "$gen"; wait "$gen" 2>/dev/null || true
