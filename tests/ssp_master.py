"""A fixed-step master driven by an SSD alone, on fmpy's SSD reader and its FMI
2.0 and 3.0 Co-Simulation bindings: each component instantiated at the FMI
version its modelDescription declares, the SSD's parameter set applied before
initialization, every connection's output copied to its input in
initialization mode (until the values settle) and after every step, every
component stepping from the
same point (libcosim's fixed-step algorithm, a Jacobi master). For the
packages libcosim cannot run (FMI 3.0), and as a second master for those it can."""

import shutil
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.ssp.ssd import find_components, get_connections, read_ssd


class Unit:
    """One component of the SSD as an fmpy Co-Simulation slave of its FMI version."""

    def __init__(self, component, unzipped, tmp):
        path = str(Path(unzipped) / component.source)
        md = read_model_description(path)
        self.version = md.fmiVersion
        self.vars = {v.name: v for v in md.modelVariables}
        self.dir = extract(path, unzipdir=str(tmp / component.name))
        kwargs = dict(
            guid=md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=component.name,
        )
        self.fmu = (FMU3Slave if self.version.startswith("3") else FMU2Slave)(**kwargs)
        self.fmu.instantiate()
        if not self.version.startswith("3"):
            self.fmu.setupExperiment(startTime=0.0)

    def set(self, name, value):
        v = self.vars[name]
        if v.type in ("Real", "Float64"):
            (self.fmu.setFloat64 if v.type == "Float64" else self.fmu.setReal)([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Int32"):
            (self.fmu.setInt32 if v.type == "Int32" else self.fmu.setInteger)([v.valueReference], [int(value)])
        else:
            raise AssertionError(f"{name}: the SSD sets a {v.type}, which this master does not")

    def get(self, name):
        v = self.vars[name]
        read = self.fmu.getFloat64 if v.type == "Float64" else self.fmu.getReal
        return read([v.valueReference])[0]

    def enter_initialization(self):
        if self.version.startswith("3"):
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.enterInitializationMode()

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def ssd_master(ssp, h, n, observe, tmp):
    """Runs the package `ssp` for `n` steps of `h` s. Returns the variables
    `observe` [(component, variable)] at t_1..t_n, shape (n, len(observe))."""
    ssd = read_ssd(str(ssp))
    unzipped = extract(str(ssp), unzipdir=str(tmp / "ssp"))
    units = {}
    try:
        for c in find_components(ssd.system):
            units[c.name] = Unit(c, unzipped, tmp)
            for binding in c.parameterBindings:
                for values in binding.parameterValues:
                    for p in values.parameters:
                        units[c.name].set(p.name, p.value)
        links = [(a.parent.name, a.name, b.parent.name, b.name) for a, b in get_connections(ssd.system)]
        for source, output, sink, input_ in links:
            assert units[source].vars[output].causality == "output", (source, output)
            assert units[sink].vars[input_].causality == "input", (sink, input_)

        def transfer():
            # Every output read before any input is set: a Jacobi transfer.
            values = [units[source].get(output) for source, output, _, _ in links]
            for (_, _, sink, input_), value in zip(links, values):
                units[sink].set(input_, value)
            return values

        for u in units.values():
            u.enter_initialization()
        # In initialization an output may depend on another component's
        # input (SwingKnee's knee_angle on thigh_angle): transfer until the
        # values settle, as a chain of feed-through is long.
        settled = None
        for _ in range(len(links) + 1):
            values = transfer()
            if values == settled:
                break
            settled = values
        else:
            raise AssertionError("the initial transfer does not settle: an algebraic loop?")
        for u in units.values():
            u.fmu.exitInitializationMode()
        rows = []
        for k in range(n):
            for u in units.values():
                u.step(k * h, h)
            rows.append([units[c].get(name) for c, name in observe])
            transfer()
    finally:
        for u in units.values():
            u.close()
        shutil.rmtree(unzipped, ignore_errors=True)
    return np.array(rows)
