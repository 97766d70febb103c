#!/usr/bin/env bash
# docs.history: scripts/check-doc-history.py passes on the real pages, fails on each kind of
# reference to past work planted in a scratch copy of them (naming the page and line), and
# lets a commit stand where a figure says what it was measured on and in docs/experiments.md.
#
#   tests/docs/history_test.sh SOURCE_DIR PYTHON
set -euo pipefail
source_dir="$1" python="$2"
check="$source_dir/scripts/check-doc-history.py"
"$python" "$check" "$source_dir"

root="$(mktemp -d "${TMPDIR:-/tmp}/imd-history-XXXXXX")"
trap 'rm -rf "$root"' EXIT
fresh_copy() {
  rm -rf "$root/docs" "$root/README.md"
  mkdir -p "$root/docs"
  cp "$source_dir/README.md" "$root/"
  cp "$source_dir"/docs/*.md "$root/docs/"
}
# plant PAGE LINE EXPECT: the check must fail and name PAGE:N (N the planted line's number).
plant() {
  local page="$1" line="$2" outcome="$3"
  fresh_copy
  printf '\n%s\n' "$line" >> "$root/$page"
  local number; number="$(wc -l < "$root/$page")"
  if "$python" "$check" "$root" > "$root/out.txt" 2>&1; then
    [ "$outcome" = pass ] && return 0
    echo "check-doc-history passed with '$line' planted in $page" >&2; cat "$root/out.txt" >&2; exit 1
  fi
  if [ "$outcome" = pass ]; then
    echo "check-doc-history failed on '$line' in $page, which is allowed" >&2; cat "$root/out.txt" >&2; exit 1
  fi
  grep -q "^$page:$number: " "$root/out.txt" || { echo "no report of $page:$number" >&2; cat "$root/out.txt" >&2; exit 1; }
}
plant README.md "The flow meets its targets since session 13's fit travel." fail
plant docs/method.md "Chosen in issue 14 on the tuning seeds." fail
plant docs/results.md "See #15 for the speed target." fail
plant docs/benchmarks.md "Against the previous default, 1.3x." fail
plant docs/benchmarks.md "Overlapping used to mean a third thread." fail
plant docs/results.md "With the defaults of then, 0.95." fail
plant README.md "1.72x against 8285a3c." fail
plant docs/experiments.md "Measured in session 16." fail
plant docs/results.md "One run, 2026-12-24, measured on main 82a48ea." pass
plant docs/benchmarks.md 'bench/against_revision.sh --rev 8285a3c --rounds 11' pass
plant docs/experiments.md "2026-12-16, 293c9c6: dense fits only." pass
plant docs/method.md "The model is used to predict each flow event's mean." pass
echo "docs.history: the real pages pass; 8 planted references fail, 4 allowed ones pass"
