#!/usr/bin/env bash
# imd run end to end, this tree's binary against an older revision's, on the same recording and
# machine, alternated round by round so that the machine's load falls on both alike. Each binary
# trains its own model (its own defaults) on the same `train` recording; the recordings are made
# by this tree's binary (the .imdev format is the older one's too), and the runs read a copy
# without the simulator's ground truth, as a user's recording is (with it, imd run also scores
# the labels, which is not the pipeline's work). Reports each side's median
# seconds and M ev/s and the ratio of the medians; --json writes them.
#
#   bench/against_revision.sh --rev REV [--preset test-hand-130] [--seed 301] [--seconds 10]
#       [--rounds 7] [--old-options "--backend cpu"] [--new-options ""] [--work DIR] [--json FILE]
#
# The revision is built (imd only, Release) in a git worktree under DIR (default
# /tmp/imd-against-revision), once; later calls reuse it (`git worktree remove DIR/tree-*` when
# done). Example, the pipeline when the
# multi-threaded corner stage began (the sequential CPU pipeline the speed target is set against):
#   bench/against_revision.sh --rev 8285a3c --old-options "--backend cpu"
set -euo pipefail
cd "$(dirname "$0")/.."
rev=""; preset=test-hand-130; seed=301; seconds=10; rounds=7
old_options="--backend cpu"; new_options=""; work=/tmp/imd-against-revision; json=""
while [ $# -gt 0 ]; do
  case "$1" in
    --rev) rev="$2"; shift 2 ;;
    --preset) preset="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --old-options) old_options="$2"; shift 2 ;;
    --new-options) new_options="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "against_revision: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$rev" ] || { echo "against_revision: --rev REV is required (see --help)" >&2; exit 2; }
new="$PWD/build/bin/imd"
[ -x "$new" ] || { echo "against_revision: $new missing: run make build first" >&2; exit 1; }
commit=$(git rev-parse --verify "$rev^{commit}") || { echo "against_revision: $rev is not a revision of this repository" >&2; exit 2; }
mkdir -p "$work"
tree="$work/tree-${commit:0:10}"
old="$tree/build/bin/imd"
if [ ! -x "$old" ]; then
  echo "[against_revision] building imd at ${commit:0:10} in $tree (once)"
  [ -d "$tree" ] || git worktree add --detach "$tree" "$commit" > /dev/null
  cmake -S "$tree" -B "$tree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$work/cmake-${commit:0:10}.log" 2>&1
  cmake --build "$tree/build" --target imd > "$work/build-${commit:0:10}.log" 2>&1 ||
    { echo "against_revision: building ${commit:0:10} failed (log: $work/build-${commit:0:10}.log)" >&2; exit 1; }
fi

data="$work/data-$seed-${seconds}s"
[ -f "$data/train/events.imdev" ] || "$new" simulate --preset train --seed "$seed" --duration 20 --out "$data/train" --quiet
[ -f "$data/$preset/events.imdev" ] || "$new" simulate --preset "$preset" --seed "$seed" --duration "$seconds" --out "$data/$preset" --quiet
"$old" train "$data/train" --out "$work/model-old" --quiet > /dev/null
"$new" train "$data/train" --out "$work/model-new" --quiet > /dev/null
recording="$data/$preset-untruthed"
mkdir -p "$recording"
cp "$data/$preset/events.imdev" "$data/$preset/joints.txt" "$data/$preset/meta.json" "$recording/"

run_once() {  # binary model options -> seconds
  # shellcheck disable=SC2086  # the options are a word list
  "$1" run "$recording" --model "$2" --out "$work/run" --quiet --json $3 | jq -r .seconds
}
# One untimed run of this tree first: the event count, and a warm page cache for both binaries.
# shellcheck disable=SC2086
events=$("$new" run "$recording" --model "$work/model-new" --out "$work/run" --quiet --json $new_options | jq -r .events)
old_s=(); new_s=()
for ((r = 1; r <= rounds; ++r)); do
  old_s+=("$(run_once "$old" "$work/model-old" "$old_options")")
  new_s+=("$(run_once "$new" "$work/model-new" "$new_options")")
  echo "[against_revision] round $r/$rounds: ${commit:0:10} ${old_s[-1]} s, this tree ${new_s[-1]} s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
old_m=$(median "${old_s[@]}"); new_m=$(median "${new_s[@]}")
summary=$(jq -n --arg rev "${commit:0:10}" --arg preset "$preset" --argjson seed "$seed" --argjson events "$events" \
  --arg old_options "$old_options" --arg new_options "$new_options" \
  --argjson old "$(printf '%s\n' "${old_s[@]}" | jq -s .)" --argjson new "$(printf '%s\n' "${new_s[@]}" | jq -s .)" \
  --argjson old_m "$old_m" --argjson new_m "$new_m" \
  '{revision: $rev, preset: $preset, seed: $seed, events: $events, old_options: $old_options, new_options: $new_options,
    old_seconds: $old, new_seconds: $new, old_median_s: $old_m, new_median_s: $new_m,
    old_mev_per_s: ($events / $old_m / 1e6), new_mev_per_s: ($events / $new_m / 1e6), speedup: ($old_m / $new_m)}')
[ -z "$json" ] || printf '%s\n' "$summary" > "$json"
jq -r '"\(.preset) seed \(.seed), \(.events) events, medians of \(.old_seconds | length) alternated rounds: \(.revision) \(.old_options): \(.old_mev_per_s * 100 | round / 100) M ev/s; this tree \(.new_options): \(.new_mev_per_s * 100 | round / 100) M ev/s; \(.speedup * 100 | round / 100)x"' <<< "$summary"
