#!/usr/bin/env python3
"""Independent motion in a real recording: a DAVIS346 turning over a room while a ball is thrown.

The recording (../shared/data/jstr_davis346_rotation_ball) has no static stretch, so the model
is trained on the recording itself, the ball being a small part of the scene's clusters, with the
options the README gives for it. Writes rotation_ball.png (two 20 ms frames: events grey, flow
events blue, those labelled independent red) and rotation_ball.json.

    PYTHONPATH=build/python python3 examples/detect_rotation_ball.py ../shared/data/jstr_davis346_rotation_ball --out out
"""

import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import imd  # noqa: E402

# Shorter cluster life, fewer events to be informative and a lower corner threshold: with the
# defaults, a third of a second of a turning camera gives no training sample.
OPTIONS = {"refresh": 0.05, "informative": 8, "corner_threshold": 4}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("recording", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    model = imd.Model.train([args.recording], **OPTIONS)
    events, info = imd.read(args.recording / "events.txt")
    pipeline = imd.Pipeline(model, info["width"], info["height"], **OPTIONS)
    t, v, source = imd.recording_velocities(args.recording)
    pipeline.push_velocities(t, v)
    # Streamed in 10 ms packets, as a robot would feed it.
    start = int(events["t"][0])
    chunks = [pipeline.process(chunk) for chunk in imd.open(args.recording / "events.txt").chunks(duration="10ms")]
    pipeline.finish()
    labelled = imd.concatenate(chunks)

    figure, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for ax, from_ms in zip(axes, (80, 200)):
        window = (start + from_ms * 1000, start + (from_ms + 20) * 1000)
        e = events[(events["t"] >= window[0]) & (events["t"] < window[1])]
        f = labelled[(labelled["t"] >= window[0]) & (labelled["t"] < window[1])]
        ax.scatter(e["x"], e["y"], s=0.2, c="0.75", linewidths=0)
        ego, independent = f[f["independent"] == 0], f[f["independent"] == 1]
        ax.scatter(ego["x"], ego["y"], s=2, c="#3060c0", linewidths=0, label="ego-motion")
        ax.scatter(independent["x"], independent["y"], s=3, c="#d02020", linewidths=0, label="independent motion")
        ax.set_xlim(0, info["width"])
        ax.set_ylim(info["height"], 0)
        ax.set_aspect("equal")
        ax.set_title(f"{from_ms}-{from_ms + 20} ms")
    axes[0].legend(loc="lower left", markerscale=4, fontsize=8)
    figure.suptitle("jstr_davis346_rotation_ball: labelled flow events (imd Python package)")
    figure.tight_layout()
    figure.savefig(args.out / "rotation_ball.png", dpi=100)

    statistics = pipeline.statistics
    summary = {"events": len(events), "velocity_source": source, "model_kind": model.kind,
               "training_samples": sum(r["training_samples"] for r in model.report["recordings"]),
               "corner_events": statistics["corner_events"], "flow_events": len(labelled),
               "independent_events": int(labelled["independent"].sum())}
    (args.out / "rotation_ball.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
