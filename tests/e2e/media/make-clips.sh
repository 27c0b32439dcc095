#!/usr/bin/env bash
# Generates the end-to-end tests' video clips (next to this script), all from ffmpeg's
# synthetic lavfi sources, so they are ours to commit (CC0, like www/media/sample.webm):
#
# frame-numbers.webm: 320x180, 10 fps, 6 s (frames 0..59), VP9 (libvpx-vp9), yuv420p, no
#   audio, about 75 KB. The top half shows the frame's own number n as 8 bits in a 4x2 grid
#   of 80x45 blocks, white for a 1 and black for a 0, most significant bit top-left, row by
#   row: bit b (0 = most significant) is the block at column b % 4, row b / 4. Blocks this
#   large survive VP9 untouched at their centres, so a test can read the number back from
#   rendered pixels. The bottom half is ffmpeg's moving testsrc2: it gives the file the size
#   of a real clip, so that a download cut at half the bytes has played some seconds first
#   (Chromium starts nothing from a few KB). A keyframe every 10 frames (each second) makes
#   seeks exact and quick; the index (Cues) is written at the front so a download that stops
#   part-way still starts playing.
# unsupported-ffv1.mkv: 64x36, 10 fps, 0.5 s, FFV1 (lossless) in Matroska: a real video
#   that Chromium cannot decode (no FFV1 decoder), for the unsupported-codec test.
#
# Needs Debian's ffmpeg (apt-get install ffmpeg). The tests use the committed files, so
# a machine that runs them needs no ffmpeg.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ffmpeg="${FFMPEG:-ffmpeg}"
command -v "$ffmpeg" >/dev/null 2>&1 || { echo "make-clips.sh: ffmpeg not found (apt-get install ffmpeg)" >&2; exit 1; }

exact=(-an -map_metadata -1 -fflags +bitexact -flags:v +bitexact -threads 1)

# lum = 255 * bit (7 - b) of N, b = column + 4 * row of the 4x2 grid.
bits="geq=lum='255*mod(floor(N/pow(2\,7-(floor(X*4/W)+4*floor(Y*2/H))))\,2)'"
"$ffmpeg" -hide_banner -loglevel error -y \
  -filter_complex "color=black:size=320x90:rate=10:duration=6,format=gray,$bits,format=yuv420p[top];
    testsrc2=size=320x90:rate=10:duration=6,format=yuv420p[bottom];[top][bottom]vstack" \
  -c:v libvpx-vp9 -crf 32 -b:v 0 -g 10 -keyint_min 10 -deadline good -cpu-used 2 \
  -cues_to_front 1 "${exact[@]}" -f webm "$here/frame-numbers.webm"

"$ffmpeg" -hide_banner -loglevel error -y \
  -f lavfi -i "testsrc2=size=64x36:rate=10:duration=0.5" \
  -c:v ffv1 -pix_fmt yuv420p "${exact[@]}" -f matroska "$here/unsupported-ffv1.mkv"

for f in frame-numbers.webm unsupported-ffv1.mkv; do
  size=$(stat -c %s "$here/$f")
  [ "$size" -lt 200000 ] || { echo "make-clips.sh: $f is $size bytes, over 200,000" >&2; exit 1; }
  echo "make-clips.sh: wrote $here/$f ($size bytes)"
done
