#!/usr/bin/env bash
# cpack -G DEB into a temporary directory; the package's file list and control fields;
# the packaged mixtool run from an extracted copy (dpkg-deb -x), nothing installed.
# Usage: deb_check.sh BUILD_DIR MIXTOOL
set -euo pipefail
build=$1 mixtool=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "deb_check: $*" >&2; exit 1; }

cpack --config "$build/CPackConfig.cmake" -G DEB -B "$tmp" >"$tmp/cpack.log" 2>&1 || { cat "$tmp/cpack.log"; fail "cpack failed"; }
debs=("$tmp"/*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "expected one .deb, got: ${debs[*]}"
deb=${debs[0]}
echo "$(basename "$deb"): $(stat -c %s "$deb") bytes"
dpkg-deb -f "$deb" Package Version Architecture Depends Recommends Suggests
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./||' | sort >"$tmp/files"
echo "$(grep -vc '/$' "$tmp/files") files"

has() { grep -qE "$1" "$tmp/files" || fail "no $1 in the package"; }
has '^usr/bin/mixtool$'
has '^usr/share/man/man1/mixtool\.1\.gz$'
has '^usr/include/mix/volumetrics\.hpp$'
has '^usr/include/mix/stats/tukey\.hpp$'
has '^usr/lib/(.*/)?libmix\.so\.0$'
has '^usr/lib/(.*/)?libmix\.a$'
has '^usr/lib/(.*/)?cmake/mix/mixConfig\.cmake$'
has '^usr/lib/(.*/)?cmake/mix/mixConfigVersion\.cmake$'
has '^usr/lib/(.*/)?pkgconfig/mix\.pc$'
! grep -E '^usr/include/.*(/detail/|/memory\.hpp$)' "$tmp/files" || fail "implementation headers packaged"
# The Python module (install component python) stays out: it would tie the package to one
# interpreter and to python3-numpy (cmake/Packaging.cmake).
! grep -E '(^|/)(dist|site)-packages/|_mixtool' "$tmp/files" || fail "the Python module is in the package"

depends=$(dpkg-deb -f "$deb" Depends)
# (libgslcblas0 comes with libgsl27: the binaries do not link it directly.)
for p in libgsl27 libfmt9 libgomp1 libstdc++6; do
  tr ',' '\n' <<<"$depends" | awk '{print $1}' | grep -qxF "$p" || fail "Depends lacks $p: $depends"
done
[[ "$(dpkg-deb -f "$deb" Recommends)" == *gnuplot-nox* ]] || fail "gnuplot-nox not recommended"

dpkg-deb -x "$deb" "$tmp/root"
got=$("$tmp/root/usr/bin/mixtool" --version) || fail "packaged mixtool --version failed"
want=$("$mixtool" --version)
[ "$got" = "$want" ] || fail "packaged mixtool --version: '$got', built: '$want'"
echo "packaged mixtool --version: $got"
zcat "$tmp/root/usr/share/man/man1/mixtool.1.gz" | grep -q '^\.TH MIXTOOL' || fail "man page has no .TH MIXTOOL header"
zcat "$tmp/root/usr/share/man/man1/mixtool.1.gz" | grep -q 'volumetrics' || fail "man page lacks the subcommands"
soname=$(find "$tmp/root/usr/lib" -name libmix.so.0 -exec objdump -p {} \; | awk '$1 == "SONAME" {print $2}')
[ "$soname" = libmix.so.0 ] || fail "libmix SONAME is '$soname'"
echo "deb_check: package complete"
