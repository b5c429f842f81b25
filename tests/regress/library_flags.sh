#!/usr/bin/env bash
# Library messages name the request's fields, never a command-line flag (issue 24, item 3;
# docs/development.md, "Library errors and command-line flags"): fails listing every string
# literal in libmix/ that holds `--word`. report/print.cpp is left out: the arguments it
# gives headless Chromium are Chromium's own flags.
# Usage: library_flags.sh SOURCE_DIR
set -u
cd "$1/libmix" || exit 2
found=$(grep -rnE --include='*.cpp' --include='*.hpp' '"' src include | grep -v '^src/report/print\.cpp:' |
  grep -vE '^[^:]*:[0-9]+:[[:space:]]*(//|\*)' | sed -E 's#//[^"]*$##' | grep -E '"[^"]*[^-a-zA-Z0-9_]--[a-zA-Z][-a-zA-Z0-9]*|"--[a-zA-Z]')
if [ -n "$found" ]; then
  echo "library strings that name a command-line flag (name the request's field; the CLI maps it in field_flags):"
  echo "$found"
  exit 1
fi
echo "no library string names a command-line flag"
