"""The stages from Python against the command line on the same files: the corner detector's
exact scores (one chunk and many), the tracker's flow, the model trained in Python against the
one `imd train` writes, the pipeline's labels byte for byte against `imd run`, and the
evaluation's figures against `imd eval`."""

import json

import numpy as np
import pytest

import imd
from conftest import read_imd_array


@pytest.fixture(scope="module")
def events_and_scores(imd_cli, test_recording, tmp_path_factory):
    out = tmp_path_factory.mktemp("corners")
    imd_cli("corners", test_recording / "events.imdev", "--out", out / "corners.imdev", "--scores", out / "scores.imdarr",
            "--quiet")
    events, info = imd.read(test_recording / "events.imdev")
    return events, info, read_imd_array(out / "scores.imdarr", "<i8")


def test_corner_scores_equal_imd_corners_in_one_chunk(events_and_scores):
    events, info, expected = events_and_scores
    scores, corner = imd.CornerDetector(info["width"], info["height"]).process(events)
    assert np.array_equal(scores, expected)
    assert corner.dtype == np.bool_ and corner.any()


@pytest.mark.parametrize("backend", ["cpu", "vulkan"])
def test_corner_scores_equal_imd_corners_in_many_chunks(events_and_scores, backend):
    events, info, expected = events_and_scores
    detector = imd.CornerDetector(info["width"], info["height"], backend=backend, threads=2)
    cuts = [0, 1, 7, 4096, 70_000, 200_001, len(events)]
    scores = np.concatenate([detector.process(events[a:b])[0] for a, b in zip(cuts, cuts[1:])])
    assert np.array_equal(scores, expected)


def test_corner_parameters_are_the_command_lines(imd_cli, test_recording, tmp_path):
    imd_cli("corners", test_recording / "events.imdev", "--preset", "paper", "--corner-threshold", 4, "--out",
            tmp_path / "c.imdev", "--scores", tmp_path / "s.imdarr", "--quiet")
    events, info = imd.read(test_recording / "events.imdev")
    scores, corner = imd.CornerDetector(info["width"], info["height"], preset="paper", corner_threshold=4).process(events)
    assert np.array_equal(scores, read_imd_array(tmp_path / "s.imdarr", "<i8"))
    corners, _ = imd.read(tmp_path / "c.imdev")
    assert np.array_equal(corners["t"], events["t"][corner]) and np.array_equal(corners["x"], events["x"][corner])


def test_tracker_flow_equals_imd_track(imd_cli, test_recording, tmp_path):
    imd_cli("track", test_recording, "--out", tmp_path / "flow.imdflow", "--quiet")
    expected = read_imd_array(tmp_path / "flow.imdflow", imd.FLOW_DTYPE)
    events, info = imd.read(test_recording / "events.imdev")
    _, corner = imd.CornerDetector(info["width"], info["height"]).process(events)
    tracker = imd.Tracker(info["width"], info["height"])
    half = len(events) // 2
    flow = imd.concatenate([tracker.process(events[:half], corner[:half]), tracker.process(events[half:], corner[half:])])
    assert flow.tobytes() == expected.tobytes()


def model_files(folder):
    files = {p.name: p.read_bytes() for p in folder.iterdir()}
    files["model.json"] = json.loads(files["model.json"])
    return files


@pytest.mark.parametrize("kind,options,cli_options", [
    (None, {}, []),
    ("svr", {"cv": 2, "c_grid": [1, 10], "gamma_grid": [0.3], "nu_grid": [0.5], "max_samples": 300},
     ["--model", "svr", "--cv", 2, "--c-grid", "1,10", "--gamma-grid", "0.3", "--nu-grid", "0.5", "--max-samples", 300]),
])
def test_model_trained_in_python_equals_imd_train(kind, options, cli_options, imd_cli, train_recording, workdir, tmp_path):
    imd_cli("train", train_recording, "--out", tmp_path / "cli", "--quiet", *cli_options)
    model = imd.Model.train([train_recording], kind=kind, **options)
    model.save(tmp_path / "python")
    assert model_files(tmp_path / "python") == model_files(tmp_path / "cli")
    assert model.report["velocity_source"] == "encoders"
    loaded = imd.Model.load(tmp_path / "cli")
    v = np.random.default_rng(3).normal(0, 20, (50, loaded.input_dimensions))
    for a, b in zip(loaded.predict(v), model.predict(v)):
        assert np.array_equal(a, b)


def test_time_offset_moves_a_shifted_log_back(train_recording, tmp_path):
    # The training log rewritten 37.4 ms late beside the same events: time_offset_us=-37400 gives
    # the original's velocities and the same model as the original.
    shifted = tmp_path / "shifted"
    shifted.mkdir()
    (shifted / "events.imdev").symlink_to(train_recording / "events.imdev")
    lines = [l.split(" ", 1) for l in (train_recording / "joints.txt").read_text().splitlines() if not l.startswith("#")]
    (shifted / "joints.txt").write_text("".join(f"{int(t) + 37400} {rest}\n" for t, rest in lines))
    t0, v0, _ = imd.recording_velocities(train_recording)
    t1, v1, _ = imd.recording_velocities(shifted, time_offset_us=-37400)
    assert np.array_equal(t0, t1) and np.array_equal(v0, v1)
    t2, _, _ = imd.recording_velocities(shifted)
    assert np.array_equal(t2, t0 + 37400)
    imd.Model.train([train_recording]).save(tmp_path / "a")
    imd.Model.train([shifted], time_offset_us=-37400).save(tmp_path / "b")
    a, b = model_files(tmp_path / "a"), model_files(tmp_path / "b")
    a["model.json"].pop("training_seconds", None), b["model.json"].pop("training_seconds", None)
    assert a == b


def test_prediction_is_symmetric_positive_definite(cli_model):
    model = imd.Model.load(cli_model)
    means, covariances = model.predict(np.zeros((4, model.input_dimensions)), x=[0, 100, 200, 303], y=[0, 50, 100, 239])
    assert means.shape == (4, 2) and covariances.shape == (4, 2, 2)
    assert np.allclose(covariances, covariances.transpose(0, 2, 1))
    assert np.all(np.linalg.eigvalsh(covariances) > 0)


def run_pipeline(model_folder, recording, chunks, **options):
    events, info = imd.read(recording / "events.imdev")
    pipeline = imd.Pipeline(imd.Model.load(model_folder), info["width"], info["height"], **options)
    t, v, _ = imd.recording_velocities(recording)
    pipeline.push_velocities(t, v)
    cuts = np.linspace(0, len(events), chunks + 1).astype(int)
    labelled = [pipeline.process(events[a:b]) for a, b in zip(cuts, cuts[1:])]
    held_back = pipeline.finish()
    return imd.concatenate(labelled + [held_back]), pipeline, held_back


# deferred: each call's last chunk is labelled with the next call or by finish(), which returns
# those labels (calls of at least 2 x 16384 events: this recording has about 400,000).
@pytest.mark.parametrize("chunks, deferred", [(1, False), (13, False), (1, True), (5, True)])
def test_pipeline_labels_equal_imd_run_byte_for_byte(chunks, deferred, imd_cli, cli_model, test_recording, tmp_path):
    # T = 2: this 1 s recording labels nothing independent at T = 4, and the labels should not all be 0.
    imd_cli("run", test_recording, "--model", cli_model, "--out", tmp_path, "--threshold", 2, "--quiet")
    expected = (tmp_path / "labelled.imdlab").read_bytes()[24:]
    labelled, pipeline, held_back = run_pipeline(cli_model, test_recording, chunks, threshold=2.0, deferred=deferred)
    assert labelled.dtype == imd.LABELLED_DTYPE
    assert labelled.tobytes() == expected
    assert (len(held_back) > 0) == deferred
    run = json.loads((tmp_path / "run.json").read_text())
    assert pipeline.statistics["independent_events"] == run["independent_events"] > 0


def test_pipeline_with_the_papers_preset_equals_imd_run(imd_cli, cli_model, test_recording, tmp_path):
    imd_cli("run", test_recording, "--model", cli_model, "--out", tmp_path, "--preset", "paper", "--threshold", 3, "--quiet")
    labelled, _, _ = run_pipeline(cli_model, test_recording, 3, preset="paper", threshold=3, overlap=True)
    assert labelled.tobytes() == (tmp_path / "labelled.imdlab").read_bytes()[24:]


def test_evaluation_equals_imd_eval(imd_cli, cli_model, test_recording, tmp_path):
    imd_cli("run", test_recording, "--model", cli_model, "--out", tmp_path, "--quiet")
    expected = json.loads(imd_cli("eval", tmp_path / "labelled.imdlab", "--truth", test_recording, "--out", tmp_path / "eval",
                                  "--json"))
    labelled = imd.read_array(tmp_path / "labelled.imdlab")
    for figures in (imd.evaluate(labelled, test_recording), imd.evaluate(str(tmp_path / "labelled.imdlab"), test_recording)):
        for key in ("flow_events", "positives", "average_precision", "precision_at_recall", "interpolated_precision",
                    "windows", "ground_truth"):
            assert figures[key] == expected[key], key


def test_simulate_writes_what_imd_simulate_writes(imd_cli, tmp_path):
    summary = imd.simulate("test-head-5", seed=4, duration=0.3, out=tmp_path / "py")
    imd_cli("simulate", "--preset", "test-head-5", "--seed", 4, "--duration", 0.3, "--out", tmp_path / "cli", "--quiet")
    for name in ("events.imdev", "labels.imdarr", "velocity.imdarr", "joints.txt", "roi.txt"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert summary["events"] == len(imd.read(tmp_path / "py" / "events.imdev")[0])


# objects=True: every event's label and object, and the tracks' rows, equal imd run's
# event_labels.imdarr, event_objects.imdarr and objects.csv, whole or in 7 deferred calls.
@pytest.mark.parametrize("chunks, deferred", [(1, False), (7, True)])
def test_pipeline_objects_equal_imd_run(chunks, deferred, imd_cli, cli_model, test_recording, tmp_path):
    imd_cli("run", test_recording, "--model", cli_model, "--out", tmp_path, "--threshold", 2, "--quiet")
    events, info = imd.read(test_recording / "events.imdev")
    pipeline = imd.Pipeline(imd.Model.load(cli_model), info["width"], info["height"], threshold=2.0, deferred=deferred, objects=True)
    t, v, _ = imd.recording_velocities(test_recording)
    pipeline.push_velocities(t, v)
    cuts = np.linspace(0, len(events), chunks + 1).astype(int)
    outputs = [pipeline.process(events[a:b]) for a, b in zip(cuts, cuts[1:])] + [pipeline.finish()]
    labels = np.concatenate([o.labels for o in outputs])
    objects = np.concatenate([o.objects for o in outputs])
    tracks = np.concatenate([o.tracks for o in outputs])
    assert len(labels) == len(events) and labels.dtype == np.uint8 and objects.dtype == np.uint32
    assert labels.tobytes() == (tmp_path / "event_labels.imdarr").read_bytes()[24:]
    assert objects.tobytes() == (tmp_path / "event_objects.imdarr").read_bytes()[24:]
    assert np.array_equal(labels == 1, objects != 0)
    assert all(o.tracks.dtype == imd.TRACK_DTYPE for o in outputs)
    rows = (tmp_path / "objects.csv").read_text().splitlines()
    assert rows[0].startswith("t_us,id,state,")
    assert len(rows) - 1 == len(tracks)
    for row, track in zip(rows[1:], tracks):
        fields = row.split(",")
        assert int(fields[0]) == track["t"] and int(fields[1]) == track["id"]
        assert fields[2] == ("tentative", "confirmed", "lost")[track["state"]]
