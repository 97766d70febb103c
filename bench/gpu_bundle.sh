#!/usr/bin/env bash
# Packs the corner and latency benchmarks for a machine with a real GPU whose image lacks this
# project's Debian packages (the device tool lends such machines; see bench/gpu_run.sh): the
# Release build's programs, the shared libraries they need beyond glibc (so that machine needs
# glibc 2.36 or newer, Debian 12's), and the UZH slice bench_corners reads. Everything lands in
# .gpu/ (git-ignored, about 35 MB), which travels as a carried path.
#
#   bash bench/gpu_bundle.sh [DATA_DIR]     # DATA_DIR: ../shared/data by default
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-../shared/data}"
build=build
bundle=.gpu

make build > /dev/null

rm -rf "$bundle.partial"
mkdir -p "$bundle.partial/bin" "$bundle.partial/lib" "$bundle.partial/data/uzh_event_camera_dataset"
cp "$build/bin/bench_corners" "$build/bin/bench_latency" "$build/bin/imd" "$bundle.partial/bin/"
# glibc's own libraries come from the machine that runs them; everything else travels.
for program in "$bundle.partial"/bin/*; do ldd "$program"; done | awk '$3 ~ /^\// {print $3}' | sort -u |
  grep -v -E '/(libc|libm|libpthread|libdl|librt|libresolv|ld-linux-x86-64)\.so' |
  while read -r library; do cp -L "$library" "$bundle.partial/lib/"; done
cp -r "$data/uzh_event_camera_dataset/shapes_rotation" "$bundle.partial/data/uzh_event_camera_dataset/"
rm -rf "$bundle"
mv "$bundle.partial" "$bundle"
du -sh "$bundle"
