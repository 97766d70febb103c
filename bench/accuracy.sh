#!/usr/bin/env bash
# The accuracy benchmark: the paper's protocol over several seeds, for two or more
# configurations side by side in one run, so that every claim is a ratio from one run.
#
# For each seed s: simulate `train` (seed s) and the seven test presets (seed s); for each
# configuration, train a model on that seed's `train` and run and score every test preset with
# it. Reports, per configuration and preset, the mean and minimum over seeds of the precision at
# 20/40/60 % recall, the average precision, the detection rate (10 ms windows) and the flow's
# relative velocity error (background median and 90th percentile, object median); overall,
# the mean and minimum over every (preset, seed). Writes OUT/accuracy.json, OUT/accuracy.md
# and OUT/precision_recall.png (each configuration's mean curve over every run, with the band
# between the lowest and highest per-preset mean curve), plus each run's eval folder (Figs. 4, 7).
#
#   bench/accuracy.sh [--seeds "301 302 303"] [--train-s 20] [--test-s 5] [--jobs 2] [--out DIR]
#                     [--presets "test-hand-120 ..."] [--config 'NAME|TRAIN OPTIONS|RUN OPTIONS']...
#
# Without --config: paper ("--preset paper --window-events 36" for both: the paper's method with
# the authors' code's q = 36 corner patch, what imd ran before its tracking additions; the
# paper's q = 2l = 10 yields no training sample in this scene) and imd (the defaults). A configuration's
# train options pick its model (configurations with the same train options share it); run
# options may add, e.g., "--oracle flow". Seeds: 201 (and 202, for the flow options) were used for tuning; 301-303, fixed
# before any result on them was seen, are the reported ones (the default); the demo uses 1
# (train) and 101-107 (tests).
set -euo pipefail
cd "$(dirname "$0")/.."
imd="$PWD/build/bin/imd"
seeds="301 302 303"
train_s=20
test_s=5
jobs=2
out=accuracy
presets="test-hand-120 test-hand-130 test-hand-140 test-hand-150 test-head-3 test-head-5 test-head-10"
configs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --train-s) train_s="$2"; shift 2 ;;
    --test-s) test_s="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --presets) presets="$2"; shift 2 ;;
    --config) configs+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "accuracy: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ ${#configs[@]} -gt 0 ] || configs=("paper|--preset paper --window-events 36|--preset paper --window-events 36" "imd||")
[ -x "$imd" ] || { echo "accuracy: $imd missing: run make build first" >&2; exit 1; }
mkdir -p "$out"/{recordings,models,runs,logs}
out="$(cd "$out" && pwd)"
started=$(date +%s)
say() { printf '[accuracy %4ds] %s\n' $(( $(date +%s) - started )) "$*"; }
# Runs the job lines of stdin (one shell command each) on $jobs workers; any failure fails all.
parallel() { xargs -d '\n' -P "$jobs" -I{} bash -c '{}' || { echo "accuracy: a job failed (logs in $out/logs)" >&2; exit 1; }; }

names=(); train_opts=(); run_opts=()
for c in "${configs[@]}"; do
  IFS='|' read -r name topt ropt <<< "$c"
  [ -n "$name" ] || { echo "accuracy: a configuration needs a name: '$c'" >&2; exit 2; }
  names+=("$name"); train_opts+=("$topt"); run_opts+=("$ropt")
done
# Recordings and models are reused within OUT only when the same imd binary made them (and, for
# recordings, with the same durations), so a rebuilt imd or changed defaults never meet stale ones.
binary=$(md5sum "$imd" | cut -c1-10)
model_key() { printf '%s %s' "$binary" "$1" | md5sum | cut -c1-10; }
recordings="$out/recordings/$binary-${train_s}s-${test_s}s"

say "simulating seeds $seeds (train ${train_s} s, tests ${test_s} s)"
for s in $seeds; do
  d="$recordings/$s"
  [ -f "$d/train/events.imdev" ] || echo "'$imd' simulate --preset train --seed $s --duration $train_s --out '$d/train' --quiet > '$out/logs/sim-train-$s.log' 2>&1"
  for p in $presets; do
    [ -f "$d/$p/events.imdev" ] || echo "'$imd' simulate --preset $p --seed $s --duration $test_s --out '$d/$p' --quiet > '$out/logs/sim-$p-$s.log' 2>&1"
  done
done | parallel

say "training ${#names[@]} configuration(s) x $(wc -w <<< "$seeds") seed(s)"
declare -A seen=()
for i in "${!names[@]}"; do
  k=$(model_key "${train_opts[$i]}")
  for s in $seeds; do
    [ -z "${seen[$k-$s]:-}" ] && [ ! -s "$out/models/$k-$s.json" ] || continue
    seen[$k-$s]=1
    echo "'$imd' train '$recordings/$s/train' --out '$out/models/$k-$s' ${train_opts[$i]} --threads 1 --json --quiet > '$out/models/$k-$s.json' 2> '$out/logs/train-$k-$s.log'"
  done
done | parallel

say "running and scoring"
for i in "${!names[@]}"; do
  k=$(model_key "${train_opts[$i]}")
  for s in $seeds; do
    for p in $presets; do
      r="$out/runs/${names[$i]}/$s/$p"
      echo "mkdir -p '$r' && '$imd' run '$recordings/$s/$p' --model '$out/models/$k-$s' --out '$r' --backend cpu --threads 1 ${run_opts[$i]} --quiet > '$out/logs/run-${names[$i]}-$s-$p.log' 2>&1 && '$imd' eval '$r/labelled.imdlab' --truth '$recordings/$s/$p' --out '$r/eval' --name '$p seed $s (${names[$i]})' >> '$out/logs/run-${names[$i]}-$s-$p.log' 2>&1 && rm '$r/labelled.imdlab'"
    done
  done
done | parallel

say "summarising"
rows=()
for i in "${!names[@]}"; do
  k=$(model_key "${train_opts[$i]}")
  for s in $seeds; do
    for p in $presets; do
      r="$out/runs/${names[$i]}/$s/$p"
      rows+=("$(jq -c -n --slurpfile d "$r/run.json" --slurpfile e "$r/eval/eval.json" --slurpfile m "$out/models/$k-$s.json" \
        --arg c "${names[$i]}" --arg p "$p" --argjson s "$s" '{
          config: $c, preset: $p, seed: $s, flow_events: $d[0].flow_events, object_flow_events: $e[0].positives,
          p20: $e[0].precision_at_recall["0.2"], p40: $e[0].precision_at_recall["0.4"], p60: $e[0].precision_at_recall["0.6"],
          ap: $e[0].average_precision, detection_rate: $e[0].windows.detection_rate,
          bg_err_median: $d[0].truth.flow_error.background_median, bg_err_p90: $d[0].truth.flow_error.background_p90,
          obj_err_median: $d[0].truth.flow_error.object_median,
          training_samples: ($m[0].training.samples // 0), curve: [$e[0].interpolated_precision[] | .precision],
          tracking_mev_per_s: $d[0].stages.tracking.mev_per_s}')")
    done
  done
done
configs_json=$(for i in "${!names[@]}"; do jq -c -n --arg n "${names[$i]}" --arg t "${train_opts[$i]}" --arg r "${run_opts[$i]}" '{name: $n, train: $t, run: $r}'; done | jq -s -c .)
printf '%s\n' "${rows[@]}" | jq -s --argjson configs "$configs_json" --arg seeds "$seeds" --argjson train_s "$train_s" --argjson test_s "$test_s" '
  def stats(f): (map(f) | {mean: (add / length), min: min});
  def summary: {p20: stats(.p20), p40: stats(.p40), p60: stats(.p60), ap: stats(.ap), detection_rate: stats(.detection_rate),
                bg_err_median: stats(.bg_err_median), bg_err_p90: stats(.bg_err_p90), obj_err_median: stats(.obj_err_median)};
  def mean_curve: (map(.curve) | transpose | map(add / length));
  {seeds: ($seeds | split(" ") | map(tonumber)), train_s: $train_s, test_s: $test_s, configs: $configs, runs: .,
   summary: (group_by(.config) | map({config: .[0].config, overall: summary, curve: mean_curve,
     presets: (group_by(.preset) | map({preset: .[0].preset} + summary + {curve: mean_curve}))}))}' > "$out/accuracy.json"

{
  echo "# imd accuracy benchmark"
  echo
  echo "Seeds $seeds; train ${train_s} s, tests ${test_s} s; cells: mean over seeds (minimum). Flow errors: relative velocity error, median (p90) of the background, median of the object."
  echo
  jq -r '.configs[] | "- **\(.name)**: train `\(.train)`, run `\(.run)`"' "$out/accuracy.json"
  echo
  echo "| preset | configuration | P@20 | P@40 | P@60 | AP | detection rate | background flow error | object flow error |"
  echo "|---|---|---|---|---|---|---|---|---|"
  jq -r 'def c(x): "\(x.mean * 100 | round) (\(x.min * 100 | round))";
         def e(x): "\(x.mean * 100 | round) %";
         [.summary[] as $s | ($s.presets[] | {preset, config: $s.config} + .), ({preset: "**all**", config: $s.config} + $s.overall)]
         | group_by(.preset) | .[] | .[] |
         "| \(.preset) | \(.config) | \(c(.p20)) | \(c(.p40)) | \(c(.p60)) | \(.ap.mean * 1000 | round / 1000) (\(.ap.min * 1000 | round / 1000)) | \(.detection_rate.mean * 1000 | round / 1000) | \(e(.bg_err_median)) (\(e(.bg_err_p90))) | \(e(.obj_err_median)) |"' "$out/accuracy.json"
} > "$out/accuracy.md"

# The curves: per configuration the mean over every run, with the band between the lowest and
# highest per-preset mean at each recall.
plot="set terminal pngcairo size 900,650 font 'sans,11'; set output '$out/precision_recall.png'; set xrange [0:1]; set yrange [0:1.02];"
plot+=" set grid; set key top right; set xlabel 'recall'; set ylabel 'precision'; set style fill transparent solid 0.2 noborder;"
plot+=" set title 'precision against recall, mean over presets and seeds $seeds (band: per-preset spread)'; plot"
sep=""
for i in "${!names[@]}"; do
  dat="$out/curve-${names[$i]}.dat"
  jq -r --arg c "${names[$i]}" '.summary[] | select(.config == $c) | . as $s | range(0; 21) as $k |
    "\($k / 20) \($s.curve[$k]) \([$s.presets[].curve[$k]] | min) \([$s.presets[].curve[$k]] | max)"' "$out/accuracy.json" > "$dat"
  plot+="$sep '$dat' using 1:3:4 with filledcurves lc $((i + 1)) notitle, '$dat' using 1:2 with linespoints lw 2 lc $((i + 1)) title '${names[$i]}'"
  sep=","
done
gnuplot -e "$plot"
say "done: $out/accuracy.md, accuracy.json, precision_recall.png"
cat "$out/accuracy.md"
