#!/usr/bin/env bash
# explorb-slam-offline on a TUM folder whose frames are not all of one size (issue 22, item 3: the
# extractor, sized for the first frame, threw and aborted the run): a clear error naming the frame,
# exit 1. The folder is explorb-sim's (a short drive in the built-in world, 640x480), with its last
# frame replaced by a render of the paper's 720 px camera.
#   other_size.sh EXPLORB_SIM EXPLORB_SLAM_OFFLINE SCRATCH
set -u
sim="$1"; offline="$2"; dir="$3/other_size"
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir"; mkdir -p "$dir"
"$sim" drive --world procedural --duration 0.3 --out "$dir/tum" > "$dir/drive.log" 2>&1 || fail "drive: $(tail -3 "$dir/drive.log")"
"$sim" render --world procedural --camera paper720 --out "$dir/big" > "$dir/render.log" 2>&1 || fail "render failed"
last_rgb=$(grep -v '^#' "$dir/tum/rgb.txt" | tail -1 | awk '{print $2}')
last_depth=$(grep -v '^#' "$dir/tum/depth.txt" | tail -1 | awk '{print $2}')
[ -n "$last_rgb" ] && [ -n "$last_depth" ] || fail "no frames in the drive's folder"
cp "$dir/big/color.png" "$dir/tum/$last_rgb"
cp "$dir/big/depth.png" "$dir/tum/$last_depth"
"$offline" --tum "$dir/tum" --out "$dir/out.tum" --vocabulary none > "$dir/offline.log" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc, expected 1: $(tail -3 "$dir/offline.log")"
grep -Eq "$last_rgb: [0-9]+x[0-9]+, expected 640x480 as the first frame" "$dir/offline.log" ||
  fail "the frame of another size is not named: $(tail -3 "$dir/offline.log")"
echo "PASS: $(grep -E "[0-9]+x[0-9]+, expected 640x480" "$dir/offline.log")"
