#!/usr/bin/env bash
# Packs the corner, latency and device-prepare benchmarks for a machine with a real GPU whose
# image lacks this project's Debian packages (the device tool lends such machines; see
# bench/gpu_run.sh): the Release build's programs, the shared libraries they need, and the UZH
# slice bench_corners and bench_device_prepare read. glibc and its loader travel apart, in
# glibc/, for a machine whose own glibc is older than Debian 12's 2.36. Everything lands in .gpu/
# (git-ignored, about 40 MB), which travels as a carried path.
#
#   bash bench/gpu_bundle.sh [DATA_DIR]     # DATA_DIR: ../shared/data by default
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-../shared/data}"
build=build
bundle=.gpu

make build > /dev/null

rm -rf "$bundle.partial"
mkdir -p "$bundle.partial/bin" "$bundle.partial/lib" "$bundle.partial/glibc" "$bundle.partial/data/uzh_event_camera_dataset"
cp "$build/bin/bench_corners" "$build/bin/bench_latency" "$build/bin/bench_device_prepare" "$build/bin/imd" "$bundle.partial/bin/"
# All of glibc goes to glibc/, not only what ldd names (a driver the Vulkan loader opens may link
# libdl or librt, which must come from the same glibc as the libc they run with), and never to
# lib/, on the library path: the machine's own loader must not pick up another glibc's libc.
glibc=(ld-linux-x86-64.so.2 libc.so.6 libm.so.6 libdl.so.2 libpthread.so.0 librt.so.1 libresolv.so.2 libutil.so.1 libanl.so.1)
for library in "${glibc[@]}"; do cp -L "/lib/x86_64-linux-gnu/$library" "$bundle.partial/glibc/"; done
for program in "$bundle.partial"/bin/*; do ldd "$program"; done | awk '$3 ~ /^\// {print $3}' | sort -u |
  while read -r library; do [ -e "$bundle.partial/glibc/$(basename "$library")" ] || cp -L "$library" "$bundle.partial/lib/"; done
cp -r "$data/uzh_event_camera_dataset/shapes_rotation" "$bundle.partial/data/uzh_event_camera_dataset/"
rm -rf "$bundle"
mv "$bundle.partial" "$bundle"
du -sh "$bundle"
