#!/usr/bin/env bash
# The installed package (install.*): `cmake --install` into a scratch prefix, then programs that
# use only that prefix, each checked against the installed imd program's own run.
#
#   tests/install/install_test.sh STEP BUILD_DIR SOURCE_DIR WORK_DIR CXX GENERATOR LIBDIR PYTHONDIR PYTHON
#
# (CXX, GENERATOR and PYTHON: the build's; LIBDIR and PYTHONDIR: where it installs libraries and
# the Python package, under the prefix.)
#
# prefix     install into WORK_DIR/prefix; simulate a recording and a training scene, train a model
#            and `imd run`, all with the installed bin/imd
# headers    every quoted include of an installed header names an installed header
# consumer   a CMake project (tests/install/consumer: find_package(imd), imd::pipeline) built
#            against the prefix labels the recording as imd run did, event for event
# pkgconfig  examples/label_recording.cpp compiled with `pkg-config --cflags --libs imd` alone
#            counts what imd run counts
# python     the installed Python package imports from the prefix and reads the recording
# deb        cpack -G DEB: the package holds the program, the headers, the CMake and pkg-config
#            files and the Python package, and depends on the libraries the program links
# cleanup    removes WORK_DIR
set -euo pipefail
step="$1" build_dir="$2" source_dir="$3" work="$4" cxx="$5" generator="$6" libdir="$7" python_dir="$8" python="$9"
prefix="$work/prefix"
fail() { echo "install.$step: $*" >&2; exit 1; }

case "$step" in
  prefix)
    rm -rf "$work"
    mkdir -p "$work"
    cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log"
    imd="$prefix/bin/imd"
    # 3 s of training scene is about the least that gives a model: with 2, every flow event is
    # labelled independent.
    "$imd" simulate --preset train --duration 3 --out "$work/train" --quiet
    "$imd" simulate --preset test-hand-130 --duration 1 --seed 7 --out "$work/rec" --quiet
    "$imd" train "$work/train" --out "$work/model" > /dev/null
    "$imd" run "$work/rec" --model "$work/model" --out "$work/run" --quiet > /dev/null
    # The comparisons below need both labels in the run.
    jq -e '.independent_events > 0 and .independent_events * 2 < .flow_events' "$work/run/run.json" > /dev/null ||
      fail "imd run labelled $(jq -r '"\(.independent_events) of \(.flow_events)"' "$work/run/run.json") flow events independent"
    echo "installed $(find "$prefix" -type f | wc -l) files into $prefix; imd run wrote $work/run"
    ;;
  headers)
    include="$prefix/include/imd"
    missing=0
    while IFS= read -r header; do
      while IFS= read -r name; do
        [ -f "$include/$name" ] || [ -f "$include/host/$name" ] || [ -f "$(dirname "$header")/$name" ] ||
          { echo "${header#"$include"/} includes \"$name\", which is not installed" >&2; missing=1; }
      done < <(sed -n 's/^#include "\(.*\)"/\1/p' "$header")
    done < <(find "$include" -name '*.hpp')
    [ "$missing" = 0 ] || fail "installed headers include headers that are not installed"
    echo "$(find "$include" -name '*.hpp' | wc -l) headers in $include; each one's includes are installed"
    ;;
  consumer)
    rm -rf "$work/consumer"
    cmake -S "$source_dir/tests/install/consumer" -B "$work/consumer" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer.log" || { cat "$work/consumer.log"; exit 1; }
    cmake --build "$work/consumer" >> "$work/consumer.log" || { cat "$work/consumer.log"; exit 1; }
    "$work/consumer/imd_consumer" "$work/rec" "$work/model" "$work/run"
    ;;
  pkgconfig)
    export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
    # shellcheck disable=SC2046  # the flags are words
    "$cxx" -O1 -o "$work/label_recording" "$source_dir/examples/label_recording.cpp" $(pkg-config --cflags --libs imd)
    expected="$(jq -r '"\(.flow_events) flow events, \(.independent_events) labelled independent motion"' "$work/run/run.json")"
    got="$("$work/label_recording" "$work/rec" "$work/model")"
    [ "$got" = "$expected" ] || fail "label_recording printed '$got'; imd run's run.json says '$expected'"
    echo "label_recording built with pkg-config: $got, as imd run"
    ;;
  python)
    PYTHONPATH="$prefix/$python_dir" PYTHONDONTWRITEBYTECODE=1 "$python" - "$prefix" "$work" <<'PY'
import json, os, sys
import imd
prefix, work = sys.argv[1:]
assert os.path.realpath(imd.__file__).startswith(os.path.realpath(prefix)), f"imd imported from {imd.__file__}, not {prefix}"
events, info = imd.read(work + "/rec/events.imdev")
expected = json.load(open(work + "/run/run.json"))["events"]
assert len(events) == expected, f"imd.read: {len(events)} events, imd run read {expected}"
print(f"the installed Python package ({imd.__file__}) reads {len(events)} events, as imd run")
PY
    ;;
  deb)
    rm -rf "$work/deb"
    cpack -G DEB --config "$build_dir/CPackConfig.cmake" -B "$work/deb" > "$work/deb.log" || { cat "$work/deb.log"; exit 1; }
    deb="$(find "$work/deb" -maxdepth 1 -name 'imd_*.deb')"
    [ -n "$deb" ] || fail "cpack wrote no imd_*.deb into $work/deb"
    contents="$(dpkg-deb -c "$deb" | awk '{print $6}')"
    for path in ./usr/bin/imd "./usr/$libdir/cmake/imd/imdConfig.cmake" "./usr/$libdir/cmake/imd/imdTargets.cmake" \
                "./usr/$libdir/pkgconfig/imd.pc" "./usr/$libdir/libimd_pipeline.a" ./usr/include/imd/pipeline/independent_motion_pipeline.hpp \
                ./usr/include/imd/host/corner_backend.hpp "./usr/$python_dir/imd/__init__.py"; do
      grep -qxF "$path" <<< "$contents" || fail "$deb has no $path"
    done
    [ "$(dpkg-deb -f "$deb" Package)" = imd ] || fail "$deb is not the package imd"
    depends="$(dpkg-deb -f "$deb" Depends)"
    for package in libc6 libstdc++6 libhdf5 libpng16 libvulkan1 libsvm python3-numpy; do
      grep -q "$package" <<< "$depends" || fail "$deb does not depend on $package (Depends: $depends)"
    done
    echo "$(basename "$deb"): $(wc -l <<< "$contents") entries; Depends: $depends"
    ;;
  cleanup)
    rm -rf "$work"
    ;;
  *)
    fail "unknown step"
    ;;
esac
