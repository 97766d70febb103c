#!/usr/bin/env bash
# make fuzz: each fuzz target of BUILD (an IMD_FUZZ build) under libFuzzer for SECONDS, from its
# seeds (scripts/fuzz-corpus.sh) and the corpus it grew in earlier runs; then a table of
# executions, coverage, corpus size and findings per target. Findings (crash-*, leak-*,
# timeout-*, oom-*) are kept in BUILD/fuzz-findings/TARGET: fix each, then copy it into
# tests/fuzz/regressions/TARGET, where make test replays it.
#   scripts/fuzz.sh BUILD [SECONDS]
set -uo pipefail
build=$1
seconds=${2:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
seeds=$build/fuzz-seeds corpus=$build/fuzz-corpus findings=$build/fuzz-findings
[ -d "$seeds" ] || IMD_DATA_DIR=${IMD_DATA_DIR:-$root/../shared/data} bash "$root/scripts/fuzz-corpus.sh" "$build/bin/imd" "$seeds" >/dev/null
printf '%-28s %12s %8s %8s %8s %s\n' target executions coverage features corpus findings
status=0
for bin in "$build"/bin/fuzz_*; do
  name=${bin##*/fuzz_}
  mkdir -p "$corpus/$name" "$findings/$name"
  log=$findings/$name/last-run.log
  # Leaks are findings too (-detect_leaks); -rss_limit_mb bounds a runaway allocation.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin" "$corpus/$name" "$seeds/$name" "$root/tests/fuzz/regressions/$name" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/$name/" >"$log" 2>&1
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*')
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*')
  corp=$(echo "$last" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*')
  found=$(find "$findings/$name" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  [ "$found" -gt 0 ] && status=1
  printf '%-28s %12s %8s %8s %8s %s\n' "$name" "${runs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$found"
done
exit $status
