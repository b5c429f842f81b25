#!/usr/bin/env bash
# End-to-end check of `mixtool report`'s HTML: builds the report into a temporary
# directory, opens index.html in headless Chromium, requires no console errors,
# takes a screenshot and requires it to be non-blank.
# Usage: html_check.sh MIXTOOL SOURCE_DIR [PROJECT]
# With PROJECT (a project file or folder, e.g. SOURCE_DIR/examples/lab-project), that
# project's whole report is built instead of the UMN report's fast sections.
set -euo pipefail
mixtool=$1
src=$2
project=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "html_check: chromium is not installed (./build.sh test installs it)" >&2
  exit 1
fi
if [ -n "$project" ]; then
  "$mixtool" report "$project" -o "$work/report" >/dev/null
else
  # The fast sections are enough to exercise tables, inline figures and heatmaps.
  "$mixtool" report "$src/datasets" -o "$work/report" --only statistics,mastercurves >/dev/null
fi
test -s "$work/report/index.html"
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$work/profile" --window-size=1280,2000)
# Console messages of the page go to stderr with --enable-logging=stderr --v=0.
timeout 120 "$browser" "${flags[@]}" --enable-logging=stderr --v=0 \
  --screenshot="$work/shot.png" "file://$work/report/index.html" >"$work/out.log" 2>"$work/err.log" || {
  echo "html_check: chromium failed" >&2; cat "$work/err.log" >&2; exit 1; }
if grep -E 'CONSOLE|Uncaught|Failed to load resource' "$work/err.log" >&2; then
  echo "html_check: the page logged console errors (above)" >&2
  exit 1
fi
test -s "$work/shot.png"
# Non-blank: enough pixels that are not the background colour.
python3 - "$work/shot.png" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
pos, idat, w, h, ctype = 8, b'', 0, 0, 0
while pos < len(data):
    n, kind = struct.unpack('>I4s', data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b'IHDR':
        w, h, depth, ctype = struct.unpack('>IIBB', body[:10])
    elif kind == b'IDAT':
        idat += body
    pos += 12 + n
raw = zlib.decompress(idat)
bpp = {2: 3, 6: 4}[ctype]
stride = w * bpp
prev = bytearray(stride)
ink = 0
i = 0
for y in range(h):
    f = raw[i]; line = bytearray(raw[i + 1:i + 1 + stride]); i += 1 + stride
    for x in range(stride):
        a = line[x - bpp] if x >= bpp else 0
        b = prev[x]; c = prev[x - bpp] if x >= bpp else 0
        if f == 1: line[x] = (line[x] + a) & 255
        elif f == 2: line[x] = (line[x] + b) & 255
        elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    for x in range(0, stride, bpp):
        if line[x] < 200 or line[x + 1] < 200 or line[x + 2] < 200:
            ink += 1
    prev = line
frac = ink / (w * h)
print(f'screenshot {w}x{h}: {100 * frac:.1f}% of pixels drawn')
sys.exit(0 if frac > 0.01 else 1)
PY
echo "html_check: ok"
