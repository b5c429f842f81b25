#!/usr/bin/env bash
# Layers as drawn (issue 24, item 6; docs/development.md): the numerical modules and their
# public headers include neither mix/io nor mix/report headers (their table adapters live
# in mix/io/*_table.hpp), and their CMake modules do not link mix_io or mix_report.
# Usage: layers.sh SOURCE_DIR
set -u
cd "$1/libmix" || exit 2
status=0
files=$(ls src/*.cpp src/stats/* src/dem/* src/tasks/* include/mix/*.hpp include/mix/stats/* include/mix/dem/* \
  include/mix/tasks/* 2>/dev/null)
# shellcheck disable=SC2086
if found=$(grep -HnE '#include +"mix/(io|report)/' $files); then
  echo "numerical code that includes an io/report header (move the adapter to mix/io):"
  echo "$found"
  status=1
fi
if found=$(grep -E '^mix_module\((stats|fit|volumetrics|gradation|compaction|mastercurve|dem|tasks|design) .*DEPS.*mix_(io|report)\b' \
  CMakeLists.txt); then
  echo "numerical modules that link mix_io or mix_report:"
  echo "$found"
  status=1
fi
[ $status = 0 ] && echo "layers as drawn: no numerical module includes or links mix/io or mix/report"
exit $status
