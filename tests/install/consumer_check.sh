#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then, from that prefix only:
#  - the installed file list (binary, headers, libraries, CMake package, mix.pc, man page;
#    no implementation header);
#  - every installed header compiles on its own (pkg-config --cflags mix);
#  - a one-liner compiled and linked with `pkg-config --cflags --libs mix` runs;
#  - examples/consumer configured with find_package(mix CONFIG), built against mix::mix and
#    mix::mix_static, run; its numbers checked against values computed by hand below.
# Usage: consumer_check.sh BUILD_DIR SOURCE_DIR LIBDIR CXX GENERATOR [LAUNCHER]
set -euo pipefail
build=$1 source=$2 libdir=$3 cxx=$4 generator=$5 launcher=${6:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "consumer_check: $*" >&2; exit 1; }

# Installed for prefix /opt/mix under DESTDIR, used from where it landed: an absolute install
# destination shows up outside the prefix, and the CMake package and mix.pc must be relocatable.
DESTDIR=$tmp/stage cmake --install "$build" --prefix /opt/mix >"$tmp/install.log" ||
  { cat "$tmp/install.log"; fail "cmake --install failed"; }
prefix=$tmp/stage/opt/mix
outside=$(cd "$tmp/stage" && find . -mindepth 1 -not -path ./opt -not -path './opt/mix' -not -path './opt/mix/*')
[ -z "$outside" ] || fail "installed outside the prefix: $outside"
(cd "$prefix" && find . \( -type f -o -type l \) | sed 's|^\./||' | sort) >"$tmp/files"
echo "installed files:"; sed 's/^/  /' "$tmp/files"
for f in bin/mixtool include/mix/volumetrics.hpp include/mix/stats/anova.hpp include/mix/mastercurve.hpp \
         "$libdir/libmix.so" "$libdir/libmix.so.0" "$libdir/libmix.a" \
         "$libdir/cmake/mix/mixConfig.cmake" "$libdir/cmake/mix/mixConfigVersion.cmake" \
         "$libdir/cmake/mix/mixTargets.cmake" "$libdir/pkgconfig/mix.pc" share/man/man1/mixtool.1.gz; do
  grep -qxF "$f" "$tmp/files" || fail "not installed: $f"
done
! grep -E '^include/.*(/detail/|/memory\.hpp$)' "$tmp/files" || fail "implementation headers installed"
! grep -E '^include/' "$tmp/files" | grep -vE '\.hpp$' || fail "non-header files under include/"
"$prefix/bin/mixtool" --version | grep -q '^mixtool ' || fail "installed mixtool --version"

# Every installed header on its own, with the prefix's and the system's include paths only.
export PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
cflags=$(pkg-config --cflags mix)
(cd "$prefix/include" && find mix -name '*.hpp' | sort) >"$tmp/headers"
while read -r h; do
  printf '#include <%s>\n' "$h" >"$tmp/one_header.cpp"
  $launcher "$cxx" -std=c++20 -fsyntax-only $cflags "$tmp/one_header.cpp" ||
    fail "installed header $h does not compile on its own against the prefix"
done <"$tmp/headers"
echo "$(wc -l <"$tmp/headers") installed headers compile on their own"

# pkg-config one-liner: Va = 100 (Gmm - Gmb) / Gmm = 100 (2.5 - 2.4) / 2.5 = 4 %.
[ "$(pkg-config --modversion mix)" != "" ] || fail "pkg-config --modversion mix"
printf '#include <mix/volumetrics.hpp>\n#include <cstdio>\nint main() { std::printf("%%.6f\\n", mix::volumetrics::air_voids(2.5, 2.4)); }\n' >"$tmp/one.cpp"
"$cxx" -std=c++20 "$tmp/one.cpp" -o "$tmp/one" $(pkg-config --cflags --libs mix) || fail "pkg-config one-liner does not build"
[ "$(LD_LIBRARY_PATH=$prefix/$libdir "$tmp/one")" = 4.000000 ] || fail "pkg-config one-liner printed the wrong air voids"
echo "pkg-config one-liner: Va = 4.000000"

# examples/consumer through find_package(mix CONFIG REQUIRED).
args=(-S "$source/examples/consumer" -B "$tmp/consumer" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx"
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
[ -n "$launcher" ] && args+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
cmake "${args[@]}" >"$tmp/configure.log" || { cat "$tmp/configure.log"; fail "configuring examples/consumer failed"; }
grep -q "mix_DIR:PATH=$prefix/" "$tmp/consumer/CMakeCache.txt" || fail "find_package(mix) did not find the prefix"
cmake --build "$tmp/consumer" >"$tmp/build.log" || { cat "$tmp/build.log"; fail "building examples/consumer failed"; }
"$tmp/consumer/consumer" >"$tmp/out" || fail "consumer failed"
"$tmp/consumer/consumer_static" >"$tmp/out_static" || fail "consumer_static failed"
cmp -s "$tmp/out" "$tmp/out_static" || fail "mix::mix and mix::mix_static builds print different numbers"
echo "consumer output:"; sed 's/^/  /' "$tmp/out"

# check NAME EXPECTED TOLERANCE
check() {
  awk -v name="$1" -v want="$2" -v tol="$3" '
    $1 == name { found = 1; d = $2 - want; if (d < 0) d = -d;
                 if (d > tol) { printf "consumer_check: %s = %s, expected %s +- %s\n", name, $2, want, tol; exit 1 } }
    END { if (!found) { printf "consumer_check: %s not printed\n", name; exit 1 } }' "$tmp/out" >&2 || exit 1
}
check_text() { grep -qx "$1 $2" "$tmp/out" || fail "$1 is not '$2'"; }

# Volumetrics of Gmm 2.500, Gmb 2.400, Pb 5.0 %, Gb 1.030, Gsb 2.650, P0.075 4.5 % (MS-2):
#   Va   = 100 (2.500 - 2.400) / 2.500                  = 4.000 %
#   Ps   = 95;  VMA = 100 - 2.400 x 95 / 2.650 = 3700/265 = 13.9623 %
#   VFA  = 100 (VMA - Va) / VMA = 100 x 2640 / 3700      = 71.3514 %
#   %Gmm = 100 x 2.400 / 2.500                          = 96.000
#   Gse  = 95 / (100/2.5 - 5/1.03) = 95 / 35.145631      = 2.703039
#   Pba  = 100 x 1.03 (Gse - 2.65) / (2.65 Gse) = 5.46298 / 7.16305 = 0.76266 %
#   Pbe  = 5 - 0.76266 x 95 / 100                       = 4.27547 %
#   DP   = 4.5 / 4.27547                                = 1.05252
check volumetrics.va_pct 4.0 1e-9
check volumetrics.vma_pct 13.9622642 1e-6
check volumetrics.vfa_pct 71.3513514 1e-6
check volumetrics.percent_gmm 96.0 1e-9
check volumetrics.gse 2.7030387 1e-6
check volumetrics.pba_pct 0.7626614 1e-6
check volumetrics.pbe_pct 4.2754717 1e-6
check volumetrics.dust_proportion 1.0525154 1e-6

# One-way ANOVA of A = {1,2,3}, B = {3,4,5}, C = {5,6,7}: means 2, 4, 6, grand mean 4;
#   SSB = 3 (4 + 0 + 4) = 24 on 2 df, SSW = 3 x 2 = 6 on 6 df, F = (24/2) / (6/6) = 12;
#   for df1 = 2, P(F > f) = (1 + 2f/df2)^(-df2/2) = (1 + 24/6)^-3 = 5^-3 = 0.008, and
#   F crit solves (1 + f/3)^-3 = 0.05: f = 3 (20^(1/3) - 1) = 5.143253 (F tables: 5.14).
check anova.ss_between 24 1e-9
check anova.ss_within 6 1e-9
check anova.df_between 2 0
check anova.df_within 6 0
check anova.f 12 1e-9
check anova.p 0.008 1e-9
check anova.f_crit 5.143253 1e-6
# Tukey: se = sqrt(MSW / n) = sqrt(1/3), q = |diff| / se = 2 sqrt 3 = 3.464102 (B-A, C-B) and
# 4 sqrt 3 = 6.928203 (C-A); q(0.05; 3, 6) = 4.34 in the studentized range tables (Harter 1960),
# so only C-A differs: letters C a, B ab, A b.
check tukey.q_crit 4.34 0.005
# Pairs as R's TukeyHSD: B-A = mean(B) - mean(A).
check tukey.B-A.diff 2 1e-9
check tukey.C-A.diff 4 1e-9
check tukey.C-B.diff 2 1e-9
check tukey.B-A.q 3.4641016 1e-6
check tukey.C-A.q 6.9282032 1e-6
check tukey.C-B.q 3.4641016 1e-6
check tukey.B-A.significant 0 0
check tukey.C-A.significant 1 0
check tukey.C-B.significant 0 0
check_text letters.A b
check_text letters.B ab
check_text letters.C a

# Master curve fitted to exact sigmoid data (consumer.cpp): the generating parameters come back,
# and |E*|(20 °C, 10 Hz) = 10^(-1 + 2.5 / (1 + exp(-0.5 - 0.6))) = 10^0.8756503 = 7.510179 GPa;
# at 4 °C, log a_T = -0.12 (-16) + 0.0006 (256) = 2.0736: 10^(-1 + 2.5 / (1 + exp(-0.5 - 0.6 x 3.0736)))
# = 10^1.2811723 = 19.10611 GPa.
check mastercurve.delta -1.0 1e-5
check mastercurve.alpha 2.5 1e-5
check mastercurve.beta -0.5 1e-5
check mastercurve.gamma -0.6 1e-5
check mastercurve.a1 -0.12 1e-6
check mastercurve.a2 0.0006 1e-7
check mastercurve.ssr 0 1e-12
check mastercurve.estar_GPa_20C_10Hz 7.510179 1e-5
check mastercurve.estar_GPa_4C_10Hz 19.10611 1e-4
echo "consumer_check: all values as computed by hand"
