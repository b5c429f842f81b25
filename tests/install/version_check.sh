#!/usr/bin/env bash
# `mixtool --version` names the project version and the commit it was built from:
# `git rev-parse --short HEAD` of the source tree (optionally "-dirty"), or "unknown"
# when the source is not a git checkout (or git cannot read it).
# Usage: version_check.sh MIXTOOL SOURCE_DIR VERSION
set -euo pipefail
mixtool=$1 source=$2 version=$3
out=$("$mixtool" --version)
if commit=$(git -C "$source" rev-parse --short HEAD 2>/dev/null); then :; else commit=unknown; fi
case "$out" in
  "mixtool $version (commit $commit)" | "mixtool $version (commit $commit-dirty)") echo "$out" ;;
  *) echo "version_check: '$out', expected 'mixtool $version (commit $commit[-dirty])' (rebuild if the binary predates the current commit)" >&2; exit 1 ;;
esac
