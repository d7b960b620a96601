#!/usr/bin/env bash
# `triaxlab-cli animate`: clear errors for a folder with no frames and for a missing ffmpeg;
# with ffmpeg on PATH, five headless frames become a video of five frames (ffprobe).
# Exits 77 (CTest SKIP_RETURN_CODE) after the error checks when ffmpeg is not installed.
# usage: animate_check.sh CLI MAKE_STATE OUT_DIR
set -euo pipefail
cli=$1 make_state=$2 out=$3
rm -rf "$out"
mkdir -p "$out/empty" "$out/frames"
fail() { echo "FAIL: $*" >&2; exit 1; }
unset DISPLAY

# Errors: no frames (bad input, exit 2), no ffmpeg (exit 1), both saying what to do.
set +e
msg=$("$cli" animate "$out/empty" --out "$out/none.mp4" 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] || fail "empty folder: exit code $rc, expected 2: $msg"
echo "$msg" | grep -q "no frame_\*.png" || fail "empty folder: unclear message: $msg"

"$make_state" "$out" > /dev/null
for k in 0 1 2 3 4; do
  "$cli" snapshot "$out/band_membrane_particles.vtp" --out "$out/frames/frame_00000$k.png" --size 320x240 \
    --color-by shear_strain --half-cut --cut-angle $((k * 30)) > /dev/null
done
set +e
msg=$(env PATH=/nonexistent "$cli" animate "$out/frames" --out "$out/nopath.mp4" 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] || fail "no ffmpeg: exit code $rc, expected 1: $msg"
echo "$msg" | grep -q "install" || fail "no ffmpeg: the message does not say to install it: $msg"
echo "error checks passed"

if ! command -v ffmpeg > /dev/null || ! command -v ffprobe > /dev/null; then
  echo "ffmpeg/ffprobe not installed: animation not checked (skipped)"
  exit 77
fi
"$cli" animate "$out/frames" --out "$out/band.mp4" --fps 5
[ -s "$out/band.mp4" ] || fail "no $out/band.mp4"
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$out/band.mp4")
[ "$frames" = 5 ] || fail "ffprobe counts $frames frames in band.mp4, expected 5"
size=$(ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=p=0 "$out/band.mp4")
[ "$size" = "320,240" ] || fail "video size $size, expected 320,240"
echo "band.mp4: $frames frames, $size"
