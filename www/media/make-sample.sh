#!/usr/bin/env bash
# Generates sample.webm (next to this script) from ffmpeg's synthetic lavfi
# "testsrc2" source: 640x360 (16:9), 30 fps, 8 s, VP9 (libvpx-vp9), yuv420p,
# no audio. Two-pass average-bitrate encode so the size is predictable
# (~300-450 KB); the script fails if the result exceeds 1,000,000 bytes.
# Needs Debian's ffmpeg (apt-get install ffmpeg), which ships libvpx-vp9.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$here/sample.webm"
ffmpeg="${FFMPEG:-ffmpeg}"
max_bytes=1000000

width=640
height=360
fps=30
seconds=8
bitrate=360k

command -v "$ffmpeg" >/dev/null 2>&1 || { echo "make-sample.sh: ffmpeg not found (apt-get install ffmpeg)" >&2; exit 1; }
encoders="$("$ffmpeg" -hide_banner -encoders 2>/dev/null)"
[[ "$encoders" == *libvpx-vp9* ]] \
  || { echo "make-sample.sh: this ffmpeg lacks the libvpx-vp9 encoder" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

src="testsrc2=size=${width}x${height}:rate=${fps}:duration=${seconds}"
common=(
  -hide_banner -loglevel error -y
  -f lavfi -i "$src"
  -an
  -c:v libvpx-vp9 -pix_fmt yuv420p
  -b:v "$bitrate" -deadline good -cpu-used 2 -row-mt 1
  -g "$fps" -keyint_min "$fps"
  -threads 1
  -passlogfile "$tmp/pass"
  -map_metadata -1 -fflags +bitexact -flags:v +bitexact
)

# Pass 1: analysis only.
"$ffmpeg" "${common[@]}" -pass 1 -f webm /dev/null
# Pass 2: the real file, written to a temporary name then moved into place.
"$ffmpeg" "${common[@]}" -pass 2 -f webm "$tmp/sample.webm"

size=$(stat -c %s "$tmp/sample.webm")
if [ "$size" -gt "$max_bytes" ]; then
  echo "make-sample.sh: sample.webm is $size bytes, over the $max_bytes-byte limit" >&2
  exit 1
fi
mv -f "$tmp/sample.webm" "$out"
echo "make-sample.sh: wrote $out ($size bytes, ${width}x${height}, ${fps} fps, ${seconds} s, VP9)"
