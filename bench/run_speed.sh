#!/usr/bin/env bash
# imd run end to end, as a user runs it, in three configurations of this tree's binary on the
# same recording, alternated round by round so that the machine's load falls on all alike:
# the defaults (every core), the defaults on one thread (--threads 1 --overlap off), and the
# paper's method (--preset paper --window-events 36, with its own model; the paper's q = 10
# yields no training sample in the simulated scene). The recording is a copy without the
# simulator's ground truth, as a user's is (with it, imd run also scores the labels). Reports
# each configuration's median seconds and M ev/s and the ratios of the medians; --json writes them.
# --without-paper leaves the paper's method out; --wait-quiet starts each run once other
# processes have left the cores idle for 0.2 s (at most 3 s of waiting; the runs that started
# busy are counted), since a shared machine's builds come and go.
#
#   bench/run_speed.sh [--preset test-hand-130] [--seed 301] [--seconds 10] [--rounds 9]
#       [--work DIR] [--json FILE] [--without-paper] [--wait-quiet]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=test-hand-130; seed=301; seconds=10; rounds=9; work=/tmp/imd-run-speed; json=""; with_paper=1; wait_quiet=0
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    --without-paper) with_paper=0; shift ;;
    --wait-quiet) wait_quiet=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "run_speed: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
imd="$PWD/build/bin/imd"
[ -x "$imd" ] || { echo "run_speed: $imd missing: run make build first" >&2; exit 1; }
paper="--preset paper --window-events 36"
data="$work/data-$seed-${seconds}s"
mkdir -p "$work"
[ -f "$data/train/events.imdev" ] || "$imd" simulate --preset train --seed "$seed" --duration 20 --out "$data/train" --quiet
[ -f "$data/$preset/events.imdev" ] || "$imd" simulate --preset "$preset" --seed "$seed" --duration "$seconds" --out "$data/$preset" --quiet
"$imd" train "$data/train" --out "$work/model" --quiet > /dev/null
# shellcheck disable=SC2086  # the options are a word list
"$imd" train "$data/train" --out "$work/model-paper" --quiet $paper > /dev/null
recording="$data/$preset-untruthed"
mkdir -p "$recording"
cp "$data/$preset/events.imdev" "$data/$preset/joints.txt" "$data/$preset/meta.json" "$recording/"

names=(defaults one-thread paper)
options=("" "--threads 1 --overlap off" "$paper")
models=("$work/model" "$work/model" "$work/model-paper")
busy_runs=0
# Whether the cores were under 10 % busy over 0.2 s (/proc/stat: user nice system idle iowait irq softirq steal).
quiet() {
  local a b
  read -r _ a1 a2 a3 a4 a5 a6 a7 a8 _ < /proc/stat; a=$((a1 + a2 + a3 + a6 + a7 + a8)); b=$((a4 + a5))
  sleep 0.2
  read -r _ c1 c2 c3 c4 c5 c6 c7 c8 _ < /proc/stat
  local busy=$((c1 + c2 + c3 + c6 + c7 + c8 - a)) idle=$((c4 + c5 - b))
  [ $((busy * 10)) -lt $((busy + idle)) ]
}
wait_for_quiet() {
  [ "$wait_quiet" = 1 ] || return 0
  for _ in $(seq 15); do quiet && return 0; done
  busy_runs=$((busy_runs + 1))
}
run_once() {  # index -> seconds
  # shellcheck disable=SC2086
  "$imd" run "$recording" --model "${models[$1]}" --out "$work/run" --quiet --json ${options[$1]} | jq -r .seconds
}
events=$("$imd" run "$recording" --model "$work/model" --out "$work/run" --quiet --json | jq -r .events)  # warms the cache
declare -a s0 s1 s2
for ((r = 1; r <= rounds; ++r)); do
  wait_for_quiet; s0+=("$(run_once 0)")
  wait_for_quiet; s1+=("$(run_once 1)")
  if [ "$with_paper" = 1 ]; then wait_for_quiet; s2+=("$(run_once 2)"); else s2+=(0); fi
  echo "[run_speed] round $r/$rounds: defaults ${s0[-1]} s, one thread ${s1[-1]} s, paper ${s2[-1]} s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
m0=$(median "${s0[@]}"); m1=$(median "${s1[@]}"); m2=$(median "${s2[@]}")
summary=$(jq -n --arg preset "$preset" --argjson seed "$seed" --argjson events "$events" --argjson rounds "$rounds" \
  --arg commit "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" --arg date "$(date -u +%F)" \
  --argjson with_paper "$with_paper" --argjson wait_quiet "$wait_quiet" --argjson busy_runs "$busy_runs" \
  --argjson m0 "$m0" --argjson m1 "$m1" --argjson m2 "$m2" \
  --argjson s0 "$(printf '%s\n' "${s0[@]}" | jq -s .)" --argjson s1 "$(printf '%s\n' "${s1[@]}" | jq -s .)" \
  --argjson s2 "$(printf '%s\n' "${s2[@]}" | jq -s .)" \
  '{date: $date, commit: $commit, preset: $preset, seed: $seed, events: $events, rounds: $rounds,
    configurations: [
      {name: "defaults", options: "", seconds: $s0, median_s: $m0, mev_per_s: ($events / $m0 / 1e6)},
      {name: "one thread", options: "--threads 1 --overlap off", seconds: $s1, median_s: $m1, mev_per_s: ($events / $m1 / 1e6)},
      (if $with_paper == 1 then {name: "paper", options: "--preset paper --window-events 36", seconds: $s2, median_s: $m2, mev_per_s: ($events / $m2 / 1e6)} else empty end)],
    defaults_over_one_thread: ($m1 / $m0), defaults_over_paper: (if $with_paper == 1 then $m2 / $m0 else null end),
    waited_for_quiet: ($wait_quiet == 1), runs_started_busy: $busy_runs}')
[ -z "$json" ] || printf '%s\n' "$summary" > "$json"
printf '%s\n' "$summary" | jq -r '"run_speed: \(.events) events of \(.preset) (seed \(.seed)), medians of \(.rounds) alternated rounds, \(.date), \(.commit)",
  (.configurations[] | "  \(.name): \(.median_s) s, \(.mev_per_s * 100 | round / 100) M ev/s"),
  "  defaults against one thread: \(.defaults_over_one_thread * 100 | round / 100)x" + (if .defaults_over_paper then "; against the paper: \(.defaults_over_paper * 100 | round / 100)x" else "" end),
  (if .waited_for_quiet then "  \(.runs_started_busy) runs started with the cores still busy after 3 s" else empty end)'
