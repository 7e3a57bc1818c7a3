#!/usr/bin/env bash
# explorb-gs against real processes on loopback. Usage: gs_tests.sh BIN_DIR SCRATCH TEST DOMAIN
#   record_play: record every topic from dds_probe, play it onto another domain, where dds_probe
#                must receive a field-by-field matching sample of every topic
#   snapshot:    PNG with map, pose graph and frontiers drawn; placeholders without a robot
#   command:     acknowledged by a robot's reader; exit 1 when nobody listens
#   watch:       plain-text view shows the published state, timing and health
set -u
bin="$1"; scratch="$2"; test="$3"; domain="$4"
probe="$bin/dds_probe"; gs="$bin/explorb-gs"
mkdir -p "$scratch"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
# Starts dds_probe in the background and returns once it is ready (its --ready file: endpoints up,
# a sender's first samples out), instead of a guessed delay.
. "$(dirname "$0")/../dds/ready.sh"
probe_ready() {
  local ready="$scratch/probe.$$.ready"
  rm -f "$ready"
  "$probe" "$@" --ready "$ready" & pids+=($!)
  wait_ready "$ready" "${pids[-1]}" 30 || fail "dds_probe $1 was not ready"
  rm -f "$ready"
}

case "$test" in
  record_play)
    rec="$scratch/record_play.mcap"; rm -f "$rec" "$rec.part"
    probe_ready send --domain "$domain" --seconds 30
    "$gs" --domain "$domain" record "$rec" --seconds 3 | tee "$scratch/record.out" || fail "record failed"
    grep -q "on 13 topics" "$scratch/record.out" || fail "not every topic was recorded"
    [ -f "$rec" ] && [ ! -f "$rec.part" ] || fail "the recording was not finished under its final name"
    "$gs" --domain $((domain + 1)) play "$rec" --wait-readers 15 > "$scratch/play.out" & pids+=($!)
    timeout 30 "$probe" expect --domain $((domain + 1)) --timeout 20 || fail "the played samples did not match"
    ;;
  snapshot)
    "$gs" --domain "$domain" snapshot "$scratch/empty" --seconds 0.5 | tee "$scratch/empty.out" || fail "snapshot without a robot"
    grep -q "map placeholder, pose graph placeholder, frontiers placeholder" "$scratch/empty.out" || fail "no placeholders"
    probe_ready send --domain "$domain" --seconds 30
    "$gs" --domain "$domain" snapshot "$scratch/full" --seconds 10 | tee "$scratch/full.out" || fail "snapshot failed"
    grep -q "map yes, pose graph yes, frontiers yes" "$scratch/full.out" || fail "not everything drawn"
    head -c 8 "$scratch/full/snapshot.png" | od -An -tx1 | grep -q "89 50 4e 47" || fail "not a PNG"
    ;;
  command)
    "$gs" --domain "$domain" command start --seconds 0.5 && fail "acknowledged with nobody listening"
    "$gs" --domain "$domain" command launch && fail "accepted a bad command"
    [ $? -eq 2 ] || fail "a bad command must exit 2"
    probe_ready expect --domain "$domain" --timeout 20
    "$gs" --domain "$domain" command start --seconds 5 | grep -q "acknowledged by the robot" || fail "not acknowledged"
    ;;
  watch)
    probe_ready send --domain "$domain" --seconds 30
    "$gs" --domain "$domain" watch --seconds 2 > "$scratch/watch.out" || fail "watch failed"
    cat "$scratch/watch.out" | tail -15
    grep -q "mission exploring  tracking ok" "$scratch/watch.out" || fail "no state"
    grep -q "demo_producer" "$scratch/watch.out" || fail "no timing"
    grep -q "drive 2: FAULT" "$scratch/watch.out" || fail "no health"
    ;;
  *) echo "unknown test $test"; exit 2 ;;
esac
echo "PASS: $test"
