#!/usr/bin/env bash
# The printed report (docs/report.md): `mixtool report --pdf --xlsx` on the fast
# sections, then
#   - report.pdf has the requested page size (A4, and Letter with --paper letter);
#   - laid out at the page's content width with the print stylesheet, no table,
#     figure, image or preformatted block is wider than the page (element boxes
#     measured by Chromium's DOM: getBoundingClientRect, recorded into the DOM and
#     read back with --dump-dom);
#   - the report's text (the DOM's, the PDF's through pdftotext when poppler-utils
#     is installed, and every figure's SVG text) holds no NaN, nan, inf or e-notation;
#   - the page logs no console message;
#   - report.xlsx holds one sheet per table (plus the contents sheet), numbers as
#     numeric cells.
# Usage: print_check.sh MIXTOOL SOURCE_DIR
set -euo pipefail
mixtool=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "print_check: chromium is not installed (./build.sh test installs it)" >&2
  exit 1
fi
fail() { echo "print_check: $*" >&2; exit 1; }

"$mixtool" report "$src/datasets" -o "$work/a4" --only statistics,mix-design,compaction,mastercurves \
  --pdf --xlsx --no-png >"$work/a4.log" || { cat "$work/a4.log" >&2; fail "mixtool report --pdf failed"; }
grep -q "wrote $work/a4/report.pdf" "$work/a4.log" || fail "no report.pdf written"
# An output directory whose name is URL syntax (space, '#', '%'): the file URL is encoded.
letter="$work/letter #1 %20"
"$mixtool" report "$src/datasets" -o "$letter" --only mastercurves --pdf --paper letter --no-png \
  >"$work/letter.log" || fail "mixtool report --paper letter failed"

# A page size that is neither is refused before anything is written.
if "$mixtool" report "$src/datasets" -o "$work/a5" --paper a5 2>"$work/a5.err"; then fail "--paper a5 accepted"; fi
grep -q "paper takes a4 or letter, not 'a5'" "$work/a5.err" || fail "--paper a5: $(cat "$work/a5.err")"
[ ! -e "$work/a5" ] || fail "--paper a5 created the output directory"

# Page sizes in PostScript points: A4 210 x 297 mm = 595.3 x 841.9, Letter 612 x 792.
python3 - "$work/a4/report.pdf" 595.3 841.9 "$letter/report.pdf" 612 792 <<'PY' || fail "wrong PDF page size"
import re, sys
args = sys.argv[1:]
for path, w, h in zip(args[0::3], args[1::3], args[2::3]):
    data = open(path, 'rb').read()
    assert data[:5] == b'%PDF-', path + ': not a PDF'
    boxes = re.findall(rb'/MediaBox\s*\[\s*([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s*\]', data)
    assert boxes, path + ': no /MediaBox'
    for b in boxes:
        x0, y0, x1, y1 = map(float, b)
        if abs((x1 - x0) - float(w)) > 1.5 or abs((y1 - y0) - float(h)) > 1.5:
            sys.exit(f'{path}: page {x1 - x0:.1f} x {y1 - y0:.1f} pt, expected {w} x {h}')
    print(f'{path}: {len(boxes)} pages of {w} x {h} pt')
PY

# The DOM at A4's content width (210 mm less 2 x 14 mm margins = 182 mm = 688 CSS px)
# with the print rules applied on screen.
measure="$work/a4/measure.html"
sed 's/@media print{/@media all{/' "$work/a4/index.html" >"$measure"
cat >>"$measure" <<'JS'
<script>
(function () {
  const page = document.documentElement.clientWidth, limit = page + 0.5;
  const wide = [];
  for (const el of document.querySelectorAll('table, figure, img, pre, svg')) {
    const r = el.getBoundingClientRect();
    if (r.right > limit || r.width > limit) wide.push((el.id || el.tagName) + ' ' + Math.round(r.width) + 'px');
  }
  // The text a reader sees, less the SHA-256 digests (hex: "9e8" is no number).
  for (const h of document.querySelectorAll('code.hash')) h.textContent = '';
  const text = document.body.innerText;
  const bad = text.match(/\b(nan|inf|infinity)\b|\d[eE][+-]\d|\d\.\d+[eE]\d/gi) || [];
  const out = document.createElement('pre');
  out.id = 'measured';
  out.textContent = 'WIDTH ' + page + ' WIDE ' + wide.length + ': ' + wide.join('; ') +
                    '\nBAD ' + bad.length + ': ' + bad.slice(0, 20).join(' ');
  document.body.appendChild(out);
})();
</script>
JS
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --hide-scrollbars --user-data-dir="$work/profile")
timeout 180 "$browser" "${flags[@]}" --window-size=688,1000 --enable-logging=stderr --v=0 --dump-dom \
  "file://$measure" >"$work/dom.html" 2>"$work/err.log" || { cat "$work/err.log" >&2; fail "chromium failed"; }
if grep -E 'CONSOLE|Uncaught|Failed to load resource' "$work/err.log" >&2; then fail "console messages (above)"; fi
result=$(python3 -c 'import html,re,sys; m=re.search(r"<pre id=\"measured\">(.*?)</pre>", open(sys.argv[1]).read(), re.S); print(html.unescape(m.group(1)) if m else "NO RESULT")' "$work/dom.html")
echo "$result"
case "$result" in
  "WIDTH 688 WIDE 0:"*) ;;
  *) fail "elements wider than the A4 page, or the page was not laid out at 688 px: $result" ;;
esac
grep -q "^BAD 0:" <<<"$result" || fail "NaN/inf/e-notation in the report's text: $result"

# Figures: the text of every SVG.
python3 - "$work/a4/figures" <<'PY' || fail "NaN/inf/e-notation in a figure"
import os, re, sys, html
bad = []
for name in sorted(os.listdir(sys.argv[1])):
    if not name.endswith('.svg'): continue
    svg = open(os.path.join(sys.argv[1], name), encoding='utf-8').read()
    for t in re.findall(r'<text[^>]*>(.*?)</text>', svg, re.S):
        t = html.unescape(re.sub(r'<[^>]+>', '', t))
        if re.search(r'\b(nan|inf|infinity)\b|\d[eE][+-]?\d', t, re.I): bad.append(f'{name}: {t!r}')
print('\n'.join(bad[:20]))
sys.exit(1 if bad else 0)
PY

# The PDF's text, when poppler-utils is installed.
if command -v pdftotext >/dev/null; then
  pdftotext "$work/a4/report.pdf" "$work/a4.txt"
  # The SHA-256 digests of Appendix A (wrapped into hex runs of 8+ characters) and the
  # commit hash of the footer (6e0bb3e) are not numbers.
  if sed -E -e 's/\b[0-9a-f]{8,}\b//g' -e 's/commit [0-9a-f]{7,40}//g' "$work/a4.txt" | grep -nEi '\b(nan|inf|infinity)\b|[0-9][eE][+-]?[0-9]' | head; then
    fail "NaN/inf/e-notation in the PDF text"
  fi
  grep -q "Appendix A" "$work/a4.txt" || fail "the PDF text has no Appendix A"
else
  echo "print_check: pdftotext not installed (poppler-utils): PDF text not checked, the DOM text was"
fi

# The workbook: one sheet per table plus Contents, numbers as numeric cells.
tables=$(ls "$work/a4/tables" | wc -l)
python3 - "$work/a4/report.xlsx" "$tables" <<'PY' || fail "report.xlsx"
import re, sys, zipfile
z = zipfile.ZipFile(sys.argv[1])
sheets = [n for n in z.namelist() if re.match(r'xl/worksheets/sheet\d+\.xml$', n)]
assert len(sheets) == int(sys.argv[2]) + 1, f'{len(sheets)} sheets for {sys.argv[2]} tables'
numbers = 0
for n in sheets:
    xml = z.read(n).decode()
    numbers += len(re.findall(r'<c r="[A-Z]+\d+"(?: s="\d+")?><v>', xml))  # no t="s": a number
    assert 'NaN' not in xml and 'inf' not in xml.lower().replace('info', ''), n
assert numbers > 500, f'only {numbers} numeric cells'
print(f'report.xlsx: {len(sheets)} sheets, {numbers} numeric cells')
PY
echo "print_check: ok"
