#!/usr/bin/env bash
# The paper's protocol on simulated data: simulate the static training scene and the test
# presets, learn the ego-motion model, label each test recording, score it, and write demo/:
# summary.md and summary.json (per preset: events, flow events, precision at 40 % recall,
# average precision, throughput), precision_recall.png (every preset's curve on one plot) and
# each preset's own curve, CSV and JSON under demo/eval/.
#
#   scripts/demo.sh [OUT]     (make demo: OUT = demo)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-demo}"
imd=build/bin/imd
train_seconds="${IMD_DEMO_TRAIN_S:-20}"
test_seconds="${IMD_DEMO_TEST_S:-5}"
presets=(test-hand-120 test-hand-130 test-hand-140 test-hand-150 test-head-3 test-head-5 test-head-10)

rm -rf "$out.partial"
mkdir -p "$out.partial"/{recordings,labelled,eval}
work="$out.partial"
step() { printf '\n== %s\n' "$*"; }

step "simulate train (${train_seconds} s)"
"$imd" simulate --preset train --duration "$train_seconds" --out "$work/recordings/train"
for p in "${presets[@]}"; do
  step "simulate $p (${test_seconds} s)"
  "$imd" simulate --preset "$p" --duration "$test_seconds" --out "$work/recordings/$p"
done
step "train the ego-motion model"
"$imd" train "$work/recordings/train" --out "$work/model" --json > "$work/model-report.json"
jq -r '.targets[] | "  \(.name): C \(.c), gamma \(.gamma), nu \(.nu), cross-validation RMSE \(.cv_rmse)"' "$work/model-report.json"
for p in "${presets[@]}"; do
  step "detect and evaluate $p"
  "$imd" detect "$work/recordings/$p" --model "$work/model" --out "$work/labelled/$p.imdlab" --json > "$work/eval/$p.detect.json"
  "$imd" eval "$work/labelled/$p.imdlab" --truth "$work/recordings/$p" --out "$work/eval/$p" --name "$p" --json > "$work/eval/$p.eval.json"
done

step "summary"
summary_rows=()
for p in "${presets[@]}"; do
  summary_rows+=("$(jq -c -n --slurpfile d "$work/eval/$p.detect.json" --slurpfile e "$work/eval/$p.eval.json" --arg p "$p" '{
      preset: $p, events: $d[0].events, corner_events: $d[0].corner_events, flow_events: $d[0].flow_events,
      object_flow_events: $e[0].positives, independent_at_T4: $d[0].independent_events,
      precision_at_recall_40: $e[0].precision_at_recall["0.4"], average_precision: $e[0].average_precision,
      mev_per_s: $d[0].mev_per_s}')")
done
printf '%s\n' "${summary_rows[@]}" | jq -s --slurpfile m "$work/model-report.json" \
  '{presets: ., model: {targets: $m[0].targets, training: $m[0].training}}' > "$work/summary.json"
{
  echo "# imd demo: independent motion on simulated recordings"
  echo
  echo "Model trained on ${train_seconds} s of \`train\`; each test preset ${test_seconds} s; T sweeps for the curves."
  echo
  echo "| preset | events | flow events | object flow events | precision at 40 % recall | average precision | M ev/s (end to end) |"
  echo "|---|---|---|---|---|---|---|"
  jq -r '.presets[] | "| \(.preset) | \(.events) | \(.flow_events) | \(.object_flow_events) | \((.precision_at_recall_40 * 1000 | round) / 10) % | \((.average_precision * 1000 | round) / 1000) | \((.mev_per_s * 100 | round) / 100) |"' "$work/summary.json"
  echo
  echo "Figures: precision_recall.png (all presets), eval/PRESET/precision_recall.png (each)."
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
echo "imd demo: results in $out/ (summary.md, summary.json, precision_recall.png, eval/)"
