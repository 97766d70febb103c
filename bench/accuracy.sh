#!/usr/bin/env bash
# The accuracy benchmark: the paper's protocol over several seeds, for two or more
# configurations side by side in one run, so that every claim is a ratio from one run.
#
# For each seed s: simulate `train` (seed s) and the seven test presets (seed s); for each
# configuration, train a model on that seed's `train` and run and score every test preset with
# it. Reports, per configuration and preset, the mean and minimum over seeds of the precision at
# 20/40/60 % recall, the average precision, the detection rate (10 ms windows) and the flow's
# relative velocity error (background median and 90th percentile, object median); and over
# every event (imd eval's dense scores: event_labels.imdarr, or where a run has none its flow
# labels alone, "corner labels only"): precision, recall, F1 and IoU, the 10 and 30 ms windows'
# success and false-alarm rate, and with the run's tracks (objects.csv) the per-object success,
# false tracks and identity switches per 10 s (for those three kinds of error the worst seed is
# the maximum); overall, the mean and minimum over every (preset, seed). Writes
# OUT/accuracy.json, OUT/accuracy.md and OUT/precision_recall.png (each configuration's mean
# curve over every run, with the band between the lowest and highest per-preset mean curve),
# plus each run's eval folder (Figs. 4, 7).
#
#   bench/accuracy.sh [--seeds "301 302 303"] [--train-s 20] [--test-s 5] [--jobs 2] [--out DIR]
#                     [--presets "test-hand-120 ..."] [--config 'NAME|TRAIN OPTIONS|RUN OPTIONS']...
#                     [--baseline time-image]
#
# --baseline time-image: also runs build/bin/time_image_baseline (the ego-motion-compensated time
# image) on every (seed, preset) with the model of imd's default training, scored by the same
# imd eval (its event_labels.imdarr alone), as the configuration `time-image` of the tables;
# skipped, saying so, when that binary is not built.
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
baseline=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --train-s) train_s="$2"; shift 2 ;;
    --test-s) test_s="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --presets) presets="$2"; shift 2 ;;
    --config) configs+=("$2"); shift 2 ;;
    --baseline) baseline="$2"; shift 2 ;;
    -h|--help) sed -n '2,34p' "$0"; exit 0 ;;
    *) echo "accuracy: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ ${#configs[@]} -gt 0 ] || configs=("paper|--preset paper --window-events 36|--preset paper --window-events 36" "imd||")
[ -x "$imd" ] || { echo "accuracy: $imd missing: run make build first" >&2; exit 1; }
baseline_bin="$PWD/build/bin/time_image_baseline"
case "$baseline" in
  "") ;;
  time-image)
    if [ ! -x "$baseline_bin" ]; then echo "accuracy: $baseline_bin not built: --baseline time-image skipped" >&2; baseline=""; fi ;;
  *) echo "accuracy: unknown baseline $baseline (time-image)" >&2; exit 2 ;;
esac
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
model_opts=("${train_opts[@]}")
[ -z "$baseline" ] || model_opts+=("")  # the baseline's model: imd's default training
for i in "${!model_opts[@]}"; do
  k=$(model_key "${model_opts[$i]}")
  for s in $seeds; do
    [ -z "${seen[$k-$s]:-}" ] && [ ! -s "$out/models/$k-$s.json" ] || continue
    seen[$k-$s]=1
    echo "'$imd' train '$recordings/$s/train' --out '$out/models/$k-$s' ${model_opts[$i]} --threads 1 --json --quiet > '$out/models/$k-$s.json' 2> '$out/logs/train-$k-$s.log'"
  done
done | parallel

say "running and scoring"
for i in "${!names[@]}"; do
  k=$(model_key "${train_opts[$i]}")
  for s in $seeds; do
    for p in $presets; do
      r="$out/runs/${names[$i]}/$s/$p"
      echo "mkdir -p '$r' && '$imd' run '$recordings/$s/$p' --model '$out/models/$k-$s' --out '$r' --backend cpu --threads 1 ${run_opts[$i]} --quiet > '$out/logs/run-${names[$i]}-$s-$p.log' 2>&1 && '$imd' eval '$r/labelled.imdlab' --truth '$recordings/$s/$p' --out '$r/eval' --name '$p seed $s (${names[$i]})' >> '$out/logs/run-${names[$i]}-$s-$p.log' 2>&1 && rm -f '$r/labelled.imdlab' '$r/event_labels.imdarr' '$r/event_objects.imdarr'"
    done
  done
done | parallel
if [ -n "$baseline" ]; then
  say "running and scoring the baseline $baseline"
  k=$(model_key "")
  for s in $seeds; do
    for p in $presets; do
      r="$out/runs/$baseline/$s/$p"
      echo "mkdir -p '$r' && '$baseline_bin' '$recordings/$s/$p' --model '$out/models/$k-$s' --out '$r' --quiet > '$out/logs/run-$baseline-$s-$p.log' 2>&1 && '$imd' eval --event-labels '$r/event_labels.imdarr' --truth '$recordings/$s/$p' --out '$r/eval' --name '$p seed $s ($baseline)' >> '$out/logs/run-$baseline-$s-$p.log' 2>&1 && rm '$r/event_labels.imdarr'"
    done
  done | parallel
fi

say "summarising"
# eval.json's figures over every event (null where a run has none, e.g. no objects.csv).
dense='def dense: {labels: .events.source, ev_precision: .events.precision, ev_recall: .events.recall, ev_f1: .events.f1,
  ev_iou: .events.iou, win10_success: .event_windows["10ms"].success_rate, win10_false_alarms: .event_windows["10ms"].false_alarm_rate,
  win30_success: .event_windows["30ms"].success_rate, win30_false_alarms: .event_windows["30ms"].false_alarm_rate,
  object_success: .objects.success_rate, object_window10_success: .objects.windows["10ms"].success_rate,
  false_tracks_per_10s: .objects.false_tracks_per_10s, identity_switches_per_10s: .objects.identity_switches_per_10s};'
rows=()
for i in "${!names[@]}"; do
  k=$(model_key "${train_opts[$i]}")
  for s in $seeds; do
    for p in $presets; do
      r="$out/runs/${names[$i]}/$s/$p"
      rows+=("$(jq -c -n --slurpfile d "$r/run.json" --slurpfile e "$r/eval/eval.json" --slurpfile m "$out/models/$k-$s.json" \
        --arg c "${names[$i]}" --arg p "$p" --argjson s "$s" "$dense"'{
          config: $c, preset: $p, seed: $s, flow_events: $d[0].flow_events, object_flow_events: $e[0].positives,
          p20: $e[0].precision_at_recall["0.2"], p40: $e[0].precision_at_recall["0.4"], p60: $e[0].precision_at_recall["0.6"],
          ap: $e[0].average_precision, detection_rate: $e[0].windows.detection_rate,
          bg_err_median: $d[0].truth.flow_error.background_median, bg_err_p90: $d[0].truth.flow_error.background_p90,
          obj_err_median: $d[0].truth.flow_error.object_median,
          training_samples: ($m[0].training.samples // 0), curve: [$e[0].interpolated_precision[] | .precision],
          tracking_mev_per_s: $d[0].stages.tracking.mev_per_s} + ($e[0] | dense)')")
    done
  done
done
if [ -n "$baseline" ]; then
  for s in $seeds; do
    for p in $presets; do
      r="$out/runs/$baseline/$s/$p"
      rows+=("$(jq -c -n --slurpfile e "$r/eval/eval.json" --arg c "$baseline" --arg p "$p" --argjson s "$s" \
        "$dense"' {config: $c, preset: $p, seed: $s} + ($e[0] | dense)')")
    done
  done
fi
configs_json=$({ for i in "${!names[@]}"; do jq -c -n --arg n "${names[$i]}" --arg t "${train_opts[$i]}" --arg r "${run_opts[$i]}" '{name: $n, train: $t, run: $r}'; done
  [ -z "$baseline" ] || jq -c -n --arg n "$baseline" '{name: $n, train: "", run: "build/bin/time_image_baseline (its defaults)"}'; } | jq -s -c .)
printf '%s\n' "${rows[@]}" | jq -s --argjson configs "$configs_json" --arg seeds "$seeds" --argjson train_s "$train_s" --argjson test_s "$test_s" '
  def stats(f): (map(f) | map(select(. != null)) | if length == 0 then null else {mean: (add / length), min: min, max: max} end);
  def summary: {p20: stats(.p20), p40: stats(.p40), p60: stats(.p60), ap: stats(.ap), detection_rate: stats(.detection_rate),
                bg_err_median: stats(.bg_err_median), bg_err_p90: stats(.bg_err_p90), obj_err_median: stats(.obj_err_median),
                labels: (map(.labels) | unique | if . == ["event_labels"] then "every event" elif . == ["flow_labels"] then "corner labels only" else join("+") end),
                ev_precision: stats(.ev_precision), ev_recall: stats(.ev_recall), ev_f1: stats(.ev_f1), ev_iou: stats(.ev_iou),
                win10_success: stats(.win10_success), win10_false_alarms: stats(.win10_false_alarms),
                win30_success: stats(.win30_success), win30_false_alarms: stats(.win30_false_alarms),
                object_success: stats(.object_success), object_window10_success: stats(.object_window10_success),
                false_tracks_per_10s: stats(.false_tracks_per_10s), identity_switches_per_10s: stats(.identity_switches_per_10s)};
  def mean_curve: (map(.curve // empty) | if length == 0 then null else transpose | map(add / length) end);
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
  jq -r 'def c(x): if x == null then "–" else "\(x.mean * 100 | round) (\(x.min * 100 | round))" end;
         def e(x): if x == null then "–" else "\(x.mean * 100 | round) %" end;
         [.summary[] as $s | ($s.presets[] | {preset, config: $s.config} + .), ({preset: "**all**", config: $s.config} + $s.overall)]
         | group_by(.preset) | .[] | .[] |
         select(.p20 != null) |
         "| \(.preset) | \(.config) | \(c(.p20)) | \(c(.p40)) | \(c(.p60)) | \(.ap.mean * 1000 | round / 1000) (\(.ap.min * 1000 | round / 1000)) | \(.detection_rate.mean * 1000 | round / 1000) | \(e(.bg_err_median)) (\(e(.bg_err_p90))) | \(e(.obj_err_median)) |"' "$out/accuracy.json"
  echo
  echo "Every event (imd eval's dense scores; labels: every event from event_labels.imdarr, or corner labels only, each flow event's label at its event and every other event 0). Cells: mean over seeds (worst seed: minimum, or maximum for false alarms, false tracks and identity switches), percent; false tracks and identity switches per 10 s."
  echo
  echo "| preset | configuration | labels | precision | recall | F1 | IoU | 10 ms success | 10 ms false alarms | 30 ms success | 30 ms false alarms | object success | false tracks / 10 s | identity switches / 10 s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  jq -r 'def c(x): if x == null then "–" else "\(x.mean * 100 | round) (\(x.min * 100 | round))" end;
         def w(x): if x == null then "–" else "\(x.mean * 100 | round) (\(x.max * 100 | round))" end;
         def n(x): if x == null then "–" else "\(x.mean * 10 | round / 10) (\(x.max * 10 | round / 10))" end;
         [.summary[] as $s | ($s.presets[] | {preset, config: $s.config} + .), ({preset: "**all**", config: $s.config} + $s.overall)]
         | group_by(.preset) | .[] | .[] |
         "| \(.preset) | \(.config) | \(.labels) | \(c(.ev_precision)) | \(c(.ev_recall)) | \(c(.ev_f1)) | \(c(.ev_iou)) | \(c(.win10_success)) | \(w(.win10_false_alarms)) | \(c(.win30_success)) | \(w(.win30_false_alarms)) | \(c(.object_success)) | \(n(.false_tracks_per_10s)) | \(n(.identity_switches_per_10s)) |"' "$out/accuracy.json"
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
