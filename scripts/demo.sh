#!/usr/bin/env bash
# The paper's protocol on simulated data: simulate the static training scene and the test
# presets (each its own seed), learn the ego-motion model, run the pipeline on each test
# recording (imd run), score it (imd eval), draw labelled frames (imd render), and write demo/:
# summary.md and summary.json (per preset: events, flow events, precision at 40 % recall,
# average precision, box IoU and detection rate per 10 ms, throughput), precision_recall.png
# (every preset's curve on one plot, the paper's Fig. 5); per preset under demo/eval/PRESET/ its
# curve, distance over time (Fig. 4), x of the events labelled independent (Fig. 7), with CSV
# and JSON, and under demo/frames/PRESET/ labelled event frames (Fig. 6).
#
#   scripts/demo.sh [OUT]     (make demo: OUT = demo)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-demo}"
imd="${IMD_DEMO_BUILD:-build}/bin/imd"   # IMD_DEMO_BUILD: another build folder
train_seconds="${IMD_DEMO_TRAIN_S:-20}"
test_seconds="${IMD_DEMO_TEST_S:-5}"
presets=(test-hand-120 test-hand-130 test-hand-140 test-hand-150 test-head-3 test-head-5 test-head-10 test-multi test-noise)

rm -rf "$out.partial"
mkdir -p "$out.partial"/{recordings,runs,eval,frames}
work="$out.partial"
step() { printf '\n== %s\n' "$*"; }

step "simulate train (${train_seconds} s)"
"$imd" simulate --preset train --duration "$train_seconds" --out "$work/recordings/train"
seed=100
for p in "${presets[@]}"; do
  seed=$((seed + 1))
  step "simulate $p (${test_seconds} s, seed $seed)"
  "$imd" simulate --preset "$p" --duration "$test_seconds" --seed "$seed" --out "$work/recordings/$p"
done
step "train the ego-motion model"
"$imd" train "$work/recordings/train" --out "$work/model" --json > "$work/model-report.json"
jq -r '"  \(.kind) model from \(.training.samples) samples" + (if .targets then ([.targets[] | "\n  \(.name): C \(.c), gamma \(.gamma), nu \(.nu), cross-validation RMSE \(.cv_rmse)"] | add) else "" end)' "$work/model-report.json"
for p in "${presets[@]}"; do
  step "run and evaluate $p"
  "$imd" run "$work/recordings/$p" --model "$work/model" --out "$work/runs/$p"
  "$imd" eval "$work/runs/$p/labelled.imdlab" --truth "$work/recordings/$p" --out "$work/eval/$p" --name "$p"
  "$imd" render "$work/recordings/$p" --labelled "$work/runs/$p/labelled.imdlab" --event-labels "$work/runs/$p/event_labels.imdarr" \
    --objects "$work/runs/$p/objects.csv" --out "$work/frames/$p" --window 20ms --every 25 --quiet
done

step "summary"
summary_rows=()
for p in "${presets[@]}"; do
  summary_rows+=("$(jq -c -n --slurpfile d "$work/runs/$p/run.json" --slurpfile e "$work/eval/$p/eval.json" --arg p "$p" '{
      preset: $p, events: $d[0].events, corner_events: $d[0].corner_events, flow_events: $d[0].flow_events,
      object_flow_events: $e[0].positives, independent_at_T4: $d[0].independent_events,
      precision_at_recall_20: $e[0].precision_at_recall["0.2"], precision_at_recall_40: $e[0].precision_at_recall["0.4"],
      average_precision: $e[0].average_precision, mean_iou: $e[0].windows.mean_iou, detection_rate: $e[0].windows.detection_rate,
      event_f1: $e[0].events.f1, window_success: $e[0].event_windows["10ms"].success_rate,
      false_alarm_rate: $e[0].event_windows["10ms"].false_alarm_rate, object_success: $e[0].objects.success_rate?,
      false_tracks_per_10s: $e[0].objects.false_tracks_per_10s, identity_switches_per_10s: $e[0].objects.identity_switches_per_10s,
      backend: $d[0].backend, device: $d[0].device, mev_per_s: $d[0].mev_per_s, stages: $d[0].stages}')")
done
printf '%s\n' "${summary_rows[@]}" | jq -s --slurpfile m "$work/model-report.json" \
  '{presets: ., model: {kind: $m[0].kind, targets: $m[0].targets, training: $m[0].training}}' > "$work/summary.json"
{
  echo "# imd demo: independent motion on simulated recordings"
  echo
  echo "Model trained on ${train_seconds} s of \`train\`; each test preset ${test_seconds} s; T sweeps for the curves;"
  echo "positives are the box's flow events while the hand moves it. Corners on $(jq -r '.presets[0].backend + " (" + .presets[0].device + ")"' "$work/summary.json")."
  echo
  echo "| preset | events | flow events | object flow events | precision at 20 % recall | precision at 40 % recall | average precision | box IoU (10 ms) | detection rate | M ev/s end to end | corners M ev/s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  jq -r '.presets[] | "| \(.preset) | \(.events) | \(.flow_events) | \(.object_flow_events) | \((.precision_at_recall_20 * 1000 | round) / 10) % | \((.precision_at_recall_40 * 1000 | round) / 10) % | \((.average_precision * 1000 | round) / 1000) | \((.mean_iou * 1000 | round) / 1000) | \((.detection_rate * 1000 | round) / 1000) | \((.mev_per_s * 100 | round) / 100) | \((.stages.corners.mev_per_s * 100 | round) / 100) |"' "$work/summary.json"
  echo
  echo "Every event (the object stage): per-event F1 against the truth, the 10 ms windows' success (box IoU >= 0.5)"
  echo "and false alarms (a label in a window without the object), each object matched to a track per 10 ms."
  echo
  echo "| preset | per-event F1 | 10 ms success | false-alarm windows | object success | false tracks / 10 s | identity switches / 10 s |"
  echo "|---|---|---|---|---|---|---|"
  jq -r '.presets[] | "| \(.preset) | \(((.event_f1 // 0) * 1000 | round) / 1000) | \(((.window_success // 0) * 1000 | round) / 1000) | \(((.false_alarm_rate // 0) * 1000 | round) / 10) % | \(((.object_success // 0) * 1000 | round) / 1000) | \(((.false_tracks_per_10s // 0) * 10 | round) / 10) | \(((.identity_switches_per_10s // 0) * 10 | round) / 10) |"' "$work/summary.json"
  echo
  echo "Figures: precision_recall.png (all presets, Fig. 5); per preset eval/PRESET/: precision_recall.png,"
  echo "distance_over_time.png (Fig. 4), independent_x_over_time.png (Fig. 7); frames/PRESET/frame_NNNNN.png (Fig. 6:"
  echo "events black, ego-motion flow blue, independent motion red, cluster velocities as arrows; every event the"
  echo "object stage labels independent magenta, each confirmed object's box and id purple)."
} > "$work/summary.md"

plot="set terminal pngcairo size 900,650 font 'sans,11'; set output '$work/precision_recall.png';"
plot+=" set datafile separator ','; set xlabel 'recall'; set ylabel 'precision'; set xrange [0:1]; set yrange [0:1.02];"
plot+=" set grid; set key top right; set title 'independent motion on simulated presets: precision against recall as T sweeps';"
plot+=" plot"
sep=""
for p in "${presets[@]}"; do
  plot+="$sep '$work/eval/$p/precision_recall.csv' every ::1 using 3:2 with lines lw 2 title '$p'"
  sep=","
done
gnuplot -e "$plot"

rm -rf "$out"
mv "$work" "$out"
step "done"
cat "$out/summary.md"
echo
echo "imd demo: results in $out/ (summary.md, summary.json, precision_recall.png, eval/, frames/)"
