#!/usr/bin/env bash
# Runs the libFuzzer targets of the fuzz preset (build/fuzz), one after the other,
# each for SECONDS on a fresh copy of its seed corpus (build/fuzz/run/<target>/; the
# committed fuzz/corpus/ is never written), under nice -n 19, and prints executions,
# coverage (edges: cov, features: ft) and findings per target; wall and CPU seconds
# (a niced fuzzer on a busy machine gets little CPU: executions follow the CPU time).
#   fuzz/run.sh [SECONDS] [TARGET...]      (./build.sh fuzz [SECONDS] calls it)
# FUZZ_RUN_DIR (default build/fuzz/run) and FUZZ_BIN_DIR (default build/fuzz/fuzz)
# move the run and the executables, e.g. for a long run beside a rebuild.
# FUZZ_BUDGET=cpu makes SECONDS the fuzzer's own CPU time (the long run: 1800 s of
# one core per target, however busy the machine); FUZZ_NICE (default 19) its niceness.
# Crash, leak, timeout (-timeout=10 s per input) or out-of-memory inputs are kept
# in build/fuzz/run/<target>-findings/; the exit status is 1 when there is one.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(csv gradation summary_stats mastercurve_json project)
build=build/fuzz
runs=${FUZZ_RUN_DIR:-$build/run}
bin=${FUZZ_BIN_DIR:-$build/fuzz}
budget=${FUZZ_BUDGET:-wall}   # wall: SECONDS of wall time; cpu: SECONDS of the fuzzer's CPU time
niceness=${FUZZ_NICE:-19}
status=0
summary=()
for t in "${targets[@]}"; do
  exe=$bin/fuzz_$t
  [ -x "$exe" ] || { echo "fuzz/run.sh: $exe not built (cmake --build --preset fuzz)" >&2; exit 2; }
  run=$runs/$t findings=$runs/$t-findings
  rm -rf "$run" "$findings" && mkdir -p "$run" "$findings"
  cp -r "$build/fuzz/seeds/$t/." "$run/"
  log=$runs/$t.log
  echo "fuzz/run.sh: $t for ${seconds}s ($(ls "$run" | wc -l) seeds), log $log" >&2
  start=$(date +%s)
  args=("$run" -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/")
  if [ "$budget" = cpu ]; then
    # SECONDS of the fuzzer's own CPU time: polled from /proc, then SIGINT, on
    # which libFuzzer prints its final stats and exits with 72.
    nice -n "$niceness" "$exe" "${args[@]}" >"$log" 2>&1 &
    pid=$!
    cpu=0
    while kill -0 "$pid" 2>/dev/null; do
      sleep 5
      ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat" 2>/dev/null) || break
      cpu=$((ticks / $(getconf CLK_TCK)))
      ((cpu >= seconds)) && { kill -INT "$pid"; break; }
    done
    wait "$pid"; rc=$?
    ((rc == 72)) && rc=0
  else
    TIMEFORMAT='%U %S'
    cpu=$( { time nice -n "$niceness" "$exe" "${args[@]}" -max_total_time="$seconds" >"$log" 2>&1; echo "rc $?" >"$log.rc"; } 2>&1)
    rc=$(sed -n 's/^rc //p' "$log.rc")
    cpu=$(awk '{printf "%d", $1 + $2}' <<<"$cpu")
  fi
  wall=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corpus=$(sed -n 's/.* corp: \([0-9]*\)\/.*/\1/p' <<<"$last")
  found=$(find "$findings" -type f | wc -l)
  if ((rc != 0 || found != 0)); then status=1; fi
  summary+=("$(printf '%-17s %6ss %6ss %12s %7s %8s %7s %9s' "$t" "$wall" "$cpu" "${execs:-?}" "${cov:-?}" "${ft:-?}" \
    "${corpus:-?}" "$found")")
  ((rc != 0)) && { echo "fuzz/run.sh: $t exited with $rc; end of $log:" >&2; tail -30 "$log" >&2; }
done
printf '%-17s %7s %7s %12s %7s %8s %7s %9s\n' target wall cpu executions cov ft corpus findings
printf '%s\n' "${summary[@]}"
exit $status
