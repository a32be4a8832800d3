"""GaitSource drives SwingKnee as FMI 3.0 FMUs: target/fmu/fmi3/GaitCoupling.ssp
(systems/SystemStructure.ssd over the FMI 3.0 FMUs) in the importers the tests
install. Neither SSP importer among them runs FMI 3.0 FMUs, and the tests below
say so (so that they fail, and ask for a real run, the day a pinned version
does): libcosim (libcosimpy 0.0.6) refuses the package, and fmpy's
`simulate_ssp` (0.3.32) instantiates every FMU of a package as FMI 2.0. The
system runs instead under a master written here on fmpy's own SSD reader and
its FMI 3.0 Co-Simulation bindings, driven by the SSD alone (components,
parameter set, connections), and it gives what libcosim gives for the FMI 2.0
package."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from libcosimpy.CosimExecution import CosimExecution

from conftest import ROOT
from ssp_master import ssd_master
from test_coupling import KNEE_OBSERVED, SSD_PATH, SSP_PATH, libcosim_run, steps_in

SSP3_PATH = ROOT / "target" / "fmu" / "fmi3" / "GaitCoupling.ssp"
BUILD = "build it with `bash scripts/build-fmu` (from the repository root)"
H = 1e-3  # s, the SSD's fixed step


def ssp3():
    if not SSP3_PATH.is_file():
        pytest.fail(f"{SSP3_PATH} does not exist: {BUILD}", pytrace=False)
    return SSP3_PATH


def test_the_fmi3_package_holds_the_ssd_and_both_fmi3_fmus():
    with zipfile.ZipFile(ssp3()) as z:
        assert z.namelist()[0] == "SystemStructure.ssd"
        assert z.read("SystemStructure.ssd") == SSD_PATH.read_bytes()
        for model in ["GaitSource", "SwingKnee"]:
            name = f"resources/{model}.fmu"
            assert z.read(name) == (ROOT / "target" / "fmu" / "fmi3" / f"{model}.fmu").read_bytes()


def test_libcosim_does_not_load_fmi3_fmus():
    """libcosim reads the package's SSD but cannot instantiate an FMI 3.0 FMU:
    from_ssp_file returns no execution. (Adding one FMI 3.0 FMU as a local
    slave crashes the process: checked in a child process.)"""
    with pytest.raises(AssertionError, match="Unable to create execution"):
        CosimExecution.from_ssp_file(str(ssp3()))
    fmu = ROOT / "target" / "fmu" / "fmi3" / "SwingKnee.fmu"
    child = (
        "from libcosimpy.CosimExecution import CosimExecution\n"
        "from libcosimpy.CosimSlave import CosimLocalSlave\n"
        "e = CosimExecution.from_step_size(1000000)\n"
        f"s = CosimLocalSlave(fmu_path={str(fmu)!r}, instance_name='knee')\n"
        "print('index', e.add_local_slave(s))\n"
    )
    run = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=120)
    print(f"libcosim adding an FMI 3.0 FMU: exit status {run.returncode}")
    assert run.returncode != 0 and "index" not in run.stdout


def test_fmpys_simulate_ssp_does_not_run_fmi3_fmus():
    """fmpy's SSP simulation makes an FMU2Slave of every FMU that is not FMI 1.0,
    which looks for the FMI 2.0 platform folder (binaries/linux64)."""
    with pytest.raises(Exception, match="binaries/linux64"):
        simulate_ssp(str(ssp3()), stop_time=0.01, step_size=H)


def test_the_fmi3_system_runs_like_libcosims_fmi2_system(tmp_path):
    """The FMI 3.0 package under the SSD-driven master, against libcosim's run of
    the FMI 2.0 package (GaitCoupling.ssp) and the same master on it."""
    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} does not exist: {BUILD}", pytrace=False)
    observe = [("knee", name) for name in KNEE_OBSERVED]
    fmi3 = ssd_master(ssp3(), H, steps_in(H), observe, tmp_path / "fmi3")
    fmi2 = ssd_master(SSP_PATH, H, steps_in(H), observe, tmp_path / "fmi2")
    _, cosim = libcosim_run(CosimExecution.from_ssp_file(str(SSP_PATH)), H)
    for i, name in enumerate(KNEE_OBSERVED):
        d_cosim = np.abs(fmi3[:, i] - cosim[("knee", name)]).max()
        d_fmi2 = np.abs(fmi3[:, i] - fmi2[:, i]).max()
        print(f"{name}: FMI 3.0 system - libcosim's FMI 2.0 system {d_cosim:.3e} rad, - the same master on FMI 2.0 {d_fmi2:.3e} rad")
        assert d_cosim <= 1e-12 and d_fmi2 == 0.0, name
    # A swing, not a constant: the knee flexes to about 62 deg (1.08 rad) and
    # is back within 0.15 rad of extension at 0.344 s.
    knee = fmi3[:, 0]
    assert 1.0 < knee.max() < 1.2 and abs(knee[-1]) < 0.15, (knee.max(), knee[-1])
