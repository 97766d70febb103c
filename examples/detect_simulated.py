#!/usr/bin/env python3
"""Independent motion in a simulated recording, end to end from Python.

Simulates a static-scene training recording and a test recording in which the hand turns a box
(seeds 21 and 22: example seeds, neither tuning nor report seeds), trains the model, runs the
pipeline on 10 ms packets with the velocities pushed as they come, scores the labels against the
simulator's truth, and draws one 20 ms frame (true object events outlined) and the precision-
recall curve. Writes simulated.png and simulated.json.

    PYTHONPATH=build/python python3 examples/detect_simulated.py --out out
"""

import argparse
import json
import pathlib
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import imd  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."))
    parser.add_argument("--duration", type=float, default=3.0, help="simulated seconds of each recording")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    with tempfile.TemporaryDirectory() as work:
        work = pathlib.Path(work)
        imd.simulate("train", seed=21, duration=args.duration, out=work / "train")
        imd.simulate("test-hand-130", seed=22, duration=args.duration, out=work / "test")
        model = imd.Model.train([work / "train"])

        reader = imd.open(work / "test" / "events.imdev")
        pipeline = imd.Pipeline(model, reader.width, reader.height)
        t, v, _ = imd.recording_velocities(work / "test")
        chunks, pushed = [], 0
        for chunk in reader.chunks(duration="10ms"):
            if len(chunk):  # the velocities up to this packet's end, as a robot's arrive
                upto = np.searchsorted(t, chunk["t"][-1], side="right")
                pipeline.push_velocities(t[pushed:upto], v[pushed:upto])
                pushed = upto
            chunks.append(pipeline.process(chunk))
        pipeline.push_velocities(t[pushed:], v[pushed:])
        pipeline.finish()
        labelled = imd.concatenate(chunks)
        figures = imd.evaluate(labelled, work / "test")

        events, _ = imd.read(work / "test" / "events.imdev")
        truth = imd.read_array(work / "test" / "labels.imdarr")
        # The 20 ms frame with the most object events.
        object_t = events["t"][truth == 1]
        bins = np.arange(events["t"][0], events["t"][-1] + 20_000, 20_000)
        frame_start = int(bins[np.argmax(np.histogram(object_t, bins)[0])]) if len(object_t) else int(bins[0])
        window = (frame_start, frame_start + 20_000)
        in_window = (events["t"] >= window[0]) & (events["t"] < window[1])
        f = labelled[(labelled["t"] >= window[0]) & (labelled["t"] < window[1])]

        figure, (ax, pr) = plt.subplots(1, 2, figsize=(11, 4.4), gridspec_kw={"width_ratios": [1.3, 1]})
        ax.scatter(events["x"][in_window], events["y"][in_window], s=0.2, c="0.75", linewidths=0)
        obj = in_window & (truth == 1)
        ax.scatter(events["x"][obj], events["y"][obj], s=0.5, c="#f0c040", linewidths=0, label="object (truth)")
        ego, independent = f[f["independent"] == 0], f[f["independent"] == 1]
        ax.scatter(ego["x"], ego["y"], s=2, c="#3060c0", linewidths=0, label="ego-motion")
        ax.scatter(independent["x"], independent["y"], s=3, c="#d02020", linewidths=0, label="independent motion")
        ax.set_xlim(0, reader.width)
        ax.set_ylim(reader.height, 0)
        ax.set_aspect("equal")
        ax.set_title(f"test-hand-130, 20 ms at {(frame_start - events['t'][0]) * 1e-6:.2f} s")
        ax.legend(loc="lower left", markerscale=4, fontsize=8)
        grid = figures["interpolated_precision"]
        pr.plot([g["recall"] for g in grid], [g["precision"] for g in grid], lw=2)
        pr.set_xlabel("recall")
        pr.set_ylabel("precision")
        pr.set_xlim(0, 1)
        pr.set_ylim(0, 1.02)
        pr.grid(True)
        pr.set_title(f"as T sweeps: average precision {figures['average_precision']:.2f}")
        figure.tight_layout()
        figure.savefig(args.out / "simulated.png", dpi=100)

    summary = {"flow_events": figures["flow_events"], "positives_at_T": int(labelled["independent"].sum()),
               "average_precision": figures["average_precision"],
               "precision_at_recall": figures["precision_at_recall"], "windows": figures["windows"]}
    (args.out / "simulated.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
