"""A thin driver over fmpy's low-level FMI 2.0 API (fmpy.fmi2.FMU2Slave) for the
tests: variables by name, log capture, and fixed-grid runs."""

from ctypes import byref

import numpy as np
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

OUTPUTS = [
    "knee_angle",
    "shank_angle",
    "shank_angular_velocity",
    "damper_length",
    "damper_velocity",
    "damper_force",
    "knee_torque",
    "stop_force",
]

INPUTS = [
    "thigh_angle",
    "thigh_angular_velocity",
    "thigh_angular_acceleration",
    "hip_acceleration_x",
    "hip_acceleration_y",
]


class FmuEnv:
    """An unzipped FMU and its model description, with variables by name;
    `outputs` are what `Slave.outputs` reads (SwingKnee's by default)."""

    def __init__(self, unzipdir, model_description, outputs=OUTPUTS):
        self.unzipdir = unzipdir
        self.md = model_description
        self.variables = {v.name: v for v in model_description.modelVariables}
        self.vr = {name: v.valueReference for name, v in self.variables.items()}
        self.output_vrs = [self.vr[n] for n in outputs]


def make_callbacks(logger):
    """fmi2CallbackFunctions with `logger(component_environment, instance_name,
    status, category, message)` (message already formatted by fmpy's native
    proxy, since the FMU logs through a "%s" format)."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    return callbacks


class Slave:
    """One FMU instance driven step by step on a fixed grid t = start + k h.

    `log` collects (status, category, message) of every message the FMU sends.
    """

    def __init__(self, env, name="swingknee"):
        self.env = env
        self.log = []
        self.fmu = FMU2Slave(
            guid=env.md.guid,
            unzipDirectory=env.unzipdir,
            modelIdentifier=env.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.callbacks = make_callbacks(self._log)
        self.start = 0.0
        self.steps = 0

    def _log(self, _env, _name, status, category, message):
        self.log.append((status, category.decode(), message.decode()))

    def messages(self):
        """The logged message texts, joined by newlines."""
        return "\n".join(m for _, _, m in self.log)

    def instantiate(self, logging_on=False):
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def free_instance(self):
        """fmi2FreeInstance without unloading the library (fmpy's freeInstance
        also dlcloses it)."""
        self.fmu.fmi2FreeInstance(self.fmu.component)
        self.fmu.component = None

    def close(self):
        """Frees the instance, if any, and unloads the library."""
        if self.fmu.component is not None:
            self.free_instance()
        self.fmu.freeLibrary()

    def set(self, values):
        """Sets variables by name, with the setter of each one's type."""
        for name, value in values.items():
            var = self.env.variables[name]
            if var.type == "Real":
                self.fmu.setReal([var.valueReference], [float(value)])
            elif var.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([var.valueReference], [int(value)])
            elif var.type == "Boolean":
                self.fmu.setBoolean([var.valueReference], [bool(value)])
            else:
                raise TypeError(f"{name}: type {var.type}")

    def get(self, names):
        return self.fmu.getReal([self.env.vr[n] for n in names])

    def initialize(self, values=None, start=0.0, stop=None):
        """setupExperiment, initialization mode with `values`, exit."""
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.set(values or {})
        self.fmu.exitInitializationMode()
        self.start = start
        self.steps = 0

    def outputs(self):
        return self.fmu.getReal(self.env.output_vrs)

    def step(self, h):
        """One doStep of `h` from the grid point start + steps h."""
        t = self.start + self.steps * h
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        self.steps += 1

    def run(self, n, h, inputs=None):
        """`n` steps of `h`; returns the outputs after each step as an (n, 8)
        array. `inputs(t)`, if given, returns a dict of input values set before
        the step starting at t."""
        rows = []
        for _ in range(n):
            if inputs is not None:
                self.set(inputs(self.start + self.steps * h))
            self.step(h)
            rows.append(self.outputs())
        return np.array(rows)


def winter_run(env, values=None, n=344, h=1e-3, name="swingknee"):
    """A fresh instance on the built-in Winter thigh (plus `values`), `n` steps of
    `h`: the outputs after each step."""
    slave = Slave(env, name)
    slave.instantiate()
    slave.initialize({"thigh_source": 2, **(values or {})})
    out = slave.run(n, h)
    slave.close()
    return out
