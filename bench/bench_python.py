#!/usr/bin/env python3
"""The pipeline from Python against the C++ library on the same events, in the same run.

Both hold a simulated recording in memory and feed it in packets of the same size, with every
velocity sample pushed first, the corner stage on the CPU path with the same threads; the C++
side is build/bin/bench_pipeline_memory. Each side runs two pipelines per round and times the
second, so both run with warm caches. Rounds alternate (C++, Python, C++, ...) so that a slow
spell of a shared machine hits both; medians and their ratio are reported. Also shows that an
array of imd's layout crosses into C++ without a copy (the address the stage reads is the
array's own).

    PYTHONPATH=build/python python3 bench/bench_python.py [--seconds 3] [--rounds 7] [--json out.json]
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import imd


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="simulated seconds of test-hand-130")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--packet", type=int, default=65536)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--build", type=pathlib.Path, default=pathlib.Path("build"))
    parser.add_argument("--json", type=pathlib.Path)
    args = parser.parse_args()
    baseline = args.build / "bin" / "bench_pipeline_memory"

    with tempfile.TemporaryDirectory() as work:
        work = pathlib.Path(work)
        # The recordings and the model from the command line, so that the Python process holds only what is timed.
        cli = args.build / "bin" / "imd"
        for preset, seconds, out in (("train", 5, "train"), ("test-hand-130", args.seconds, "test")):
            subprocess.run([str(cli), "simulate", "--preset", preset, "--seed", "1", "--duration", str(seconds), "--out",
                            str(work / out), "--quiet"], check=True)
        subprocess.run([str(cli), "train", str(work / "train"), "--out", str(work / "model"), "--quiet"], check=True)
        model = imd.Model.load(work / "model")
        events, info = imd.read(work / "test" / "events.imdev")
        t, v, _ = imd.recording_velocities(work / "test")
        zero_copy = imd._imd._event_address(imd.as_events(events)) == events.ctypes.data
        packets = [events[i:i + args.packet] for i in range(0, len(events), args.packet)]

        def python_pipeline():
            pipeline = imd.Pipeline(model, info["width"], info["height"], backend="cpu", threads=args.threads)
            pipeline.push_velocities(t, v)
            start = time.perf_counter()
            labelled = sum(len(pipeline.process(p)) for p in packets)
            pipeline.finish()
            elapsed = time.perf_counter() - start
            stages = pipeline.statistics
            return elapsed, labelled, stages["corner_seconds"] + stages["tracking_seconds"] + stages["classification_seconds"]

        def python_round():
            python_pipeline()  # a first pipeline warms the caches, as the C++ side's first round does
            return python_pipeline()

        def cpp_round():
            out = subprocess.run([str(baseline), str(work / "test"), "--model", str(work / "model"), "--packet", str(args.packet),
                                  "--threads", str(args.threads), "--rounds", "2"], capture_output=True, text=True,
                                 check=True).stdout
            result = json.loads(out)
            # The second round: its process has touched its memory once, as the Python process has.
            stages = result["stages"][1]
            return result["seconds"][1], result["labelled"], sum(stages.values())

        cpp, python, cpp_stages, python_stages = [], [], [], []
        for _ in range(args.rounds):
            s, cpp_labelled, in_stages = cpp_round()
            cpp.append(s)
            cpp_stages.append(in_stages)
            s, python_labelled, in_stages = python_round()
            python.append(s)
            python_stages.append(in_stages)
        if cpp_labelled != python_labelled:
            raise SystemExit(f"the two sides labelled {cpp_labelled} and {python_labelled} events")

    result = {
        "events": len(events), "labelled": python_labelled, "packet": args.packet, "threads": args.threads,
        "rounds": args.rounds, "zero_copy_in": bool(zero_copy),
        "cpp_median_s": statistics.median(cpp), "python_median_s": statistics.median(python),
        "cpp_mev_per_s": len(events) / statistics.median(cpp) / 1e6,
        "python_mev_per_s": len(events) / statistics.median(python) / 1e6,
        "python_over_cpp": statistics.median(python) / statistics.median(cpp),
        # The time inside the pipeline's stages (its own clocks): what the binding adds is the rest.
        "cpp_in_stages_median_s": statistics.median(cpp_stages), "python_in_stages_median_s": statistics.median(python_stages),
        "cpp_seconds": cpp, "python_seconds": python,
    }
    print(f"{len(events):,} events in packets of {args.packet:,}, {args.threads} threads, {args.rounds} rounds: "
          f"C++ {result['cpp_mev_per_s']:.2f} M ev/s, Python {result['python_mev_per_s']:.2f} M ev/s; "
          f"Python/C++ time {result['python_over_cpp']:.3f}; in the stages {result['cpp_in_stages_median_s']:.3f} s "
          f"and {result['python_in_stages_median_s']:.3f} s; zero copy in: {zero_copy}")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
