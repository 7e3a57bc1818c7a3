# Runs inside the vcan VM: the wheel-drive control path on a real vcan0 (can_scenarios: the
# master's own code against two emulated CiA 402 drives), with candump as an outside witness of
# the start-up sequence and the SYNC rate, then 10 s under cangen's random traffic.
set -eu

echo "== scenarios on vcan0, candump recording"
# candump ends when the bus-fault scenario takes vcan0 down: started again, it records on after.
: >/tmp/bus.log
(while :; do candump -L vcan0 >>/tmp/bus.log 2>/dev/null || true; sleep 0.05; done) &
dump=$!
sleep 0.2
# TCG emulates the CPU: a 100 Hz cycle costs more than the robot's 1 ms budget here, and the
# emulation stalls for tens of milliseconds now and then: late cycles skip (the scheduler's
# policy), so the in-program SYNC count over 2 s is only reported loosely (50 %) and the timing
# bounds get 150 ms of slack; the wire's median SYNC period (below) keeps the 2 % bound.
./can_scenarios --transport socketcan --interface vcan0 --budget-ms 20 --sync-tolerance 0.5 --slack-ms 150
kill "$dump"; wait "$dump" 2>/dev/null || true; killall candump 2>/dev/null || true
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

# SYNC intervals as candump timestamped them (emulated time: TCG). The emulation stalls now and
# then, and a late control cycle skips to the current period (the scheduler's overrun policy), so
# the period is judged by the median interval; the mean and the longest gap are reported.
grep ' 080#$' /tmp/bus.log | sed 's/^(\([0-9.]*\)).*/\1/' | awk 'NR > 1 { print $1 - prev } { prev = $1 }' | sort -n >/tmp/sync.txt
awk '{ d[NR] = $1; sum += $1 } END {
       n = NR; median = d[int((n + 1) / 2)]; mean = sum / n;
       printf "SYNC: %d intervals, median %.2f ms, mean %.2f ms (%.1f Hz), longest %.2f ms\n", n, 1000 * median, 1000 * mean, 1 / mean, 1000 * d[n];
       if (n < 300 || median < 0.0098 || median > 0.0102) { print "FAIL: SYNC period not 10 ms within 2 %"; exit 1 } }' /tmp/sync.txt
echo "ok   SYNC period 10 ms within 2 % on the wire (median)"

echo "== 10 s of random traffic (cangen) while the base drives"
# cangen starts once the drives are enabled: random frames include EMCYs and NMT commands, which
# legitimately stop the base; what must hold is that nothing crashes and the cycle keeps its rate.
./can_scenarios --transport socketcan --interface vcan0 --budget-ms 20 --slack-ms 150 --soak 10 &
scen=$!
sleep 2
cangen vcan0 -g 1 -I r -L r -D r >/dev/null 2>&1 &
gen=$!
rc=0; wait "$scen" || rc=$?
kill "$gen"; wait "$gen" 2>/dev/null || true
exit "$rc"
