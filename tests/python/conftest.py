"""Shared fixtures: the imd command line (the C++ reference the package is checked against),
the real recordings, and a short simulated recording with a model trained by `imd train`."""

import os
import pathlib
import subprocess

import numpy as np
import pytest


def _imd_binary():
    path = os.environ.get("IMD_BIN")
    if not path:
        pytest.fail("IMD_BIN is not set: run the Python tests through ctest (make test)")
    return path


@pytest.fixture(scope="session")
def imd_cli():
    """Runs `imd ARGS...`; fails the test with its stderr when it exits non-zero."""
    binary = _imd_binary()

    def run(*args):
        done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        if done.returncode != 0:
            pytest.fail(f"imd {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done.stdout

    return run


@pytest.fixture(scope="session")
def data_dir():
    path = os.environ.get("IMD_DATA_DIR")
    if not path or not pathlib.Path(path).is_dir():
        pytest.fail("IMD_DATA_DIR does not name the real recordings' folder (../shared/data)")
    return pathlib.Path(path)


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("imd")


@pytest.fixture(scope="session")
def train_recording(imd_cli, workdir):
    out = workdir / "train"
    imd_cli("simulate", "--preset", "train", "--seed", 11, "--duration", 1.5, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def test_recording(imd_cli, workdir):
    out = workdir / "test"
    imd_cli("simulate", "--preset", "test-hand-130", "--seed", 12, "--duration", 1.0, "--out", out, "--quiet")
    return out


@pytest.fixture(scope="session")
def cli_model(imd_cli, workdir, train_recording):
    out = workdir / "model"
    imd_cli("train", train_recording, "--out", out, "--quiet")
    return out


def read_native(path):
    """An imd native event file decoded here, by its documented layout (src/io/native_format.hpp)."""
    raw = pathlib.Path(path).read_bytes()
    assert raw[:8] == b"\x89IMDEVT\n"
    width, height = np.frombuffer(raw[16:24], "<u4")
    count = int(np.frombuffer(raw[24:32], "<u8")[0])
    records = np.frombuffer(raw[32:], np.dtype({"names": ["t", "x", "y", "p"], "formats": ["<i8", "<u2", "<u2", "u1"],
                                                "offsets": [0, 8, 10, 12], "itemsize": 16}))
    assert len(records) == count
    return records, (int(width), int(height))


def read_imd_array(path, dtype):
    """An imd per-event array (.imdarr, .imdlab) decoded here: a 24-byte header, then the elements."""
    raw = pathlib.Path(path).read_bytes()
    assert raw[:8] == b"\x89IMDARR\n"
    return np.frombuffer(raw[24:], dtype)
