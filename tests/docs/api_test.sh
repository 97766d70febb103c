#!/usr/bin/env bash
# docs.api: Doxygen builds the API reference from the public headers without one warning (an
# undocumented public class or member, a bad command in a comment). Built in a scratch folder, so
# the test leaves build/docs (make docs) alone.
#
#   tests/docs/api_test.sh DOXYFILE
set -euo pipefail
doxyfile="$1"
command -v doxygen > /dev/null || { echo "docs.api: doxygen is missing (scripts/install-deps.sh installs it)" >&2; exit 1; }
out="$(mktemp -d "${TMPDIR:-/tmp}/imd-api-XXXXXX")"
trap 'rm -rf "$out"' EXIT
{ cat "$doxyfile"; echo "OUTPUT_DIRECTORY = $out"; echo "WARN_LOGFILE = $out/warnings.log"; } | doxygen - > "$out/doxygen.log" 2>&1 \
  || { cat "$out/doxygen.log" >&2; exit 1; }
[ -f "$out/html/index.html" ] || { echo "docs.api: no html/index.html was written" >&2; exit 1; }
if [ -s "$out/warnings.log" ]; then
  echo "docs.api: $(grep -c 'warning:' "$out/warnings.log") Doxygen warnings in the public headers:" >&2
  cat "$out/warnings.log" >&2
  exit 1
fi
echo "docs.api: the reference built without a warning ($(find "$out/html" -name '*.html' | wc -l) pages)"
