"""The examples run, write their PNG and JSON, and on the real recording give what the command
line gives with the same options."""

import json
import os
import pathlib
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"


def run_example(name, *args):
    subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], check=True, env=os.environ, capture_output=True)


def is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_rotation_ball_example_equals_the_command_line(data_dir, imd_cli, tmp_path):
    recording = data_dir / "jstr_davis346_rotation_ball"
    run_example("detect_rotation_ball.py", recording, "--out", tmp_path)
    assert is_png(tmp_path / "rotation_ball.png")
    summary = json.loads((tmp_path / "rotation_ball.json").read_text())
    options = ["--refresh", 0.05, "--informative", 8, "--corner-threshold", 4]
    imd_cli("train", recording, "--out", tmp_path / "model", "--quiet", *options)
    run = json.loads(imd_cli("run", recording, "--model", tmp_path / "model", "--out", tmp_path / "run", "--json", *options))
    assert summary["velocity_source"] == run["velocity_source"] == "gyro"
    for key in ("corner_events", "flow_events", "independent_events"):
        assert summary[key] == run[key], key


def test_simulated_example_scores_its_labels(tmp_path):
    run_example("detect_simulated.py", "--out", tmp_path, "--duration", 1.5)
    assert is_png(tmp_path / "simulated.png")
    summary = json.loads((tmp_path / "simulated.json").read_text())
    assert summary["flow_events"] > 0 and 0 < summary["average_precision"] <= 1
