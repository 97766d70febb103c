#!/usr/bin/env bash
# docs.tutorial: docs/tutorial.md's runnable blocks run as written, in order, from a scratch root
# holding a link to the build (they simulate their own short recordings, so this takes seconds).
#
#   tests/docs/tutorial_test.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
source_dir="$1" build_dir="$2" python="$3"
root="$(mktemp -d "${TMPDIR:-/tmp}/imd-tutorial-XXXXXX")"
trap 'rm -rf "$root"' EXIT
ln -s "$build_dir" "$root/build"
"$python" "$source_dir/scripts/readme-blocks.py" --root "$root" --python "$python" "$source_dir/docs/tutorial.md"
