"""Fixtures of the FMU tests: the repository, the packaged FMU, and the model's own
reference trajectories (from `cargo run -p swingknee-model --example trajectory`)."""

import functools
import io
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from fmu_helpers import INPUTS, FmuEnv

ROOT = Path(__file__).resolve().parent.parent
FMU_PATH = ROOT / "target" / "fmu" / "SwingKnee.fmu"
GAIT_SOURCE_PATH = ROOT / "target" / "fmu" / "GaitSource.fmu"


def _packaged(path):
    if not path.is_file():
        pytest.fail(
            f"{path} does not exist: build it first with `bash scripts/build-fmu` "
            "(from the repository root)",
            pytrace=False,
        )
    return str(path)


@pytest.fixture(scope="session")
def root():
    """The repository root."""
    return ROOT


@pytest.fixture(scope="session")
def fmu_path():
    """The packaged FMU (target/fmu/SwingKnee.fmu), as a string."""
    return _packaged(FMU_PATH)


@pytest.fixture(scope="session")
def gait_source_path():
    """The packaged GaitSource FMU (target/fmu/GaitSource.fmu), as a string."""
    return _packaged(GAIT_SOURCE_PATH)


def _unzipped(path, tmp_path_factory, **kwargs):
    unzipdir = tmp_path_factory.mktemp(Path(path).stem)
    with zipfile.ZipFile(path) as zf:
        zf.extractall(unzipdir)
    return FmuEnv(str(unzipdir), fmpy.read_model_description(path), **kwargs)


@pytest.fixture(scope="session")
def env(fmu_path, tmp_path_factory):
    """The FMU unzipped once for the session, with its model description."""
    return _unzipped(fmu_path, tmp_path_factory)


@pytest.fixture(scope="session")
def gait_env(gait_source_path, tmp_path_factory):
    """GaitSource.fmu unzipped once for the session; its outputs are the five
    thigh and hip signals, SwingKnee's inputs."""
    return _unzipped(gait_source_path, tmp_path_factory, outputs=INPUTS)


@functools.lru_cache(maxsize=None)
def _trajectory(args):
    command = [
        "cargo", "run", "--release", "-q", "-p", "swingknee-model",
        "--example", "trajectory", "--", *args,
    ]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    data = np.genfromtxt(io.StringIO(done.stdout), delimiter=",", names=True)
    if data.size < 2:
        raise RuntimeError(f"{' '.join(command)} printed no trajectory:\n{done.stdout[:500]}")
    return data


@pytest.fixture(scope="session")
def reference():
    """`reference(damper, convention, source, t_end, output_step, with_inputs=False)`:
    the model's trajectory as a numpy structured array (columns named as the CSV
    header), computed once per session and argument list."""

    def get(damper, convention, source, t_end, output_step, with_inputs=False):
        args = (damper, convention, source, repr(float(t_end)), repr(float(output_step)))
        if with_inputs:
            args += ("--with-inputs",)
        return _trajectory(args)

    return get
