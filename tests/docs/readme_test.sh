#!/usr/bin/env bash
# docs.readme: the README's runnable blocks run as written after `make demo`, and its C++ excerpt
# is the example's code; the example counts what `imd run` counts. To stay quick, the demo here is
# a short one (IMD_DEMO_TRAIN_S, IMD_DEMO_TEST_S) in a scratch root beside links to the build.
#
#   tests/docs/readme_test.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
source_dir="$1" build_dir="$2" python="$3"
root="$(mktemp -d "${TMPDIR:-/tmp}/imd-readme-XXXXXX")"
trap 'rm -rf "$root"' EXIT
ln -s "$build_dir" "$root/build"
ln -s "$source_dir/examples" "$root/examples"

IMD_DEMO_TRAIN_S="${IMD_DEMO_TRAIN_S:-8}" IMD_DEMO_TEST_S="${IMD_DEMO_TEST_S:-1}" IMD_DEMO_BUILD="$build_dir" \
  bash "$source_dir/scripts/demo.sh" "$root/demo" > "$root/demo.log" 2>&1 || { cat "$root/demo.log"; exit 1; }
"$python" "$source_dir/scripts/readme-blocks.py" --root "$root" --python "$python" "$source_dir/README.md"

# The example against imd run on the same recording and model (out/ is what the README's blocks wrote).
expected="$(jq -r '"\(.flow_events) flow events, \(.independent_events) labelled independent motion"' "$root/out/run/run.json")"
got="$("$build_dir/bin/label_recording" "$root/demo/recordings/test-hand-130" "$root/out/model")"
if [ "$got" != "$expected" ]; then
  echo "label_recording printed '$got'; imd run's run.json says '$expected'" >&2
  exit 1
fi
echo "label_recording: $got, as imd run"
