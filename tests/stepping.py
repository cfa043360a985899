"""Step an FMU (FMI 2.0 or 3.0) through fmpy with a schedule of inputs and
record every output after every step: the same drive for the pythonfmu and
the native FMUs, so their results can be compared value for value."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import fmpy
import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave


@dataclass
class Run:
    outputs: dict[str, np.ndarray]     # name -> one value per communication point, t = 0 first
    times: np.ndarray
    failed_at: int | None = None       # the step whose doStep failed, if any
    messages: list[str] = field(default_factory=list)


def _scalar_outputs(md):
    return [v for v in md.modelVariables if v.causality == "output" and not v.dimensions]


class Stepper:
    """One instance, its outputs read by type after each step."""

    def __init__(self, path, start_values=None, name="stepper"):
        self.md = fmpy.read_model_description(path)
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.unzipped = fmpy.extract(path)
        self.messages = []
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.unzipped,
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.variables = {v.name: v for v in self.md.modelVariables}
        if self.fmi3:
            self.fmu.instantiate(loggingOn=True, logMessage=self._log3)
        else:
            from fmi_helpers import capturing_callbacks
            self.fmu.instantiate(loggingOn=True, callbacks=capturing_callbacks(self.messages))
        start_values = dict(start_values or {})
        structural = {n: start_values.pop(n) for n in list(start_values) if self.is_structural(n)}
        if structural:          # FMI 3.0: a structural parameter is set in configuration mode only
            self.fmu.enterConfigurationMode()
            for name, value in structural.items():
                self.set(name, value)
            self.fmu.exitConfigurationMode()
        for name, value in start_values.items():
            self.set(name, value)
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.outputs = _scalar_outputs(self.md)
        self.time = 0.0

    def is_structural(self, name):
        return self.fmi3 and self.variables[name].causality == "structuralParameter"

    def _log3(self, env, status, category, message):
        self.messages.append(message.decode())

    def set(self, name, value):
        v = self.variables[name]
        if v.type in ("Real", "Float64"):
            (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)([v.valueReference], [float(value)])
        elif v.type == "UInt64":
            self.fmu.setUInt64([v.valueReference], [int(value)])
        else:
            (self.fmu.setInt32 if self.fmi3 else self.fmu.setInteger)([v.valueReference], [int(value)])

    def get(self, name):
        v = self.variables[name]
        if v.type in ("Real", "Float64"):
            if self.fmi3:
                n = int(self.get(v.dimensions[0].variable.name)) if v.dimensions else 1   # its structural size
                values = self.fmu.getFloat64([v.valueReference], nValues=n)
                return np.array(values) if v.dimensions else values[0]
            return self.fmu.getReal([v.valueReference])[0]
        if v.type == "UInt64":
            return self.fmu.getUInt64([v.valueReference])[0]
        return (self.fmu.getInt32 if self.fmi3 else self.fmu.getInteger)([v.valueReference])[0]

    def read(self):
        return {v.name: self.get(v.name) for v in self.outputs}

    def step(self, h):
        if self.fmi3:
            self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        else:
            self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def serialized_state(self) -> bytes:
        """The FMU's state now, as the bytes a host would store."""
        state = self.fmu.getFMUState() if self.fmi3 else self.fmu.getFMUstate()
        try:
            return (self.fmu.serializeFMUState if self.fmi3 else self.fmu.serializeFMUstate)(state)
        finally:
            (self.fmu.freeFMUState if self.fmi3 else self.fmu.freeFMUstate)(state)

    def restore(self, data: bytes, time: float):
        """Back to the state in ``data`` (taken at ``time``)."""
        state = (self.fmu.deserializeFMUState if self.fmi3 else self.fmu.deSerializeFMUstate)(data)
        try:
            (self.fmu.setFMUState if self.fmi3 else self.fmu.setFMUstate)(state)
        finally:
            (self.fmu.freeFMUState if self.fmi3 else self.fmu.freeFMUstate)(state)
        self.time = time

    def close(self):
        try:
            self.fmu.terminate()
        except FMICallException:
            pass
        self.fmu.freeInstance()


def run(path, start_values=None, n_steps=2000, step=1e-4, inputs=None, name="run") -> Run:
    """Run ``n_steps`` steps of ``step``; ``inputs(k, t)`` gives the inputs of step k as a dict."""
    s = Stepper(path, start_values, name)
    rows, times, failed = [s.read()], [0.0], None
    try:
        for k in range(n_steps):
            t = k * step
            for name_, value in (inputs(k, t) if inputs else {}).items():
                s.set(name_, value)
            try:
                s.fmu.doStep(t, step) if not s.fmi3 else s.fmu.doStep(currentCommunicationPoint=t,
                                                                        communicationStepSize=step)
            except FMICallException:
                failed = k
                rows.append(s.read())
                times.append(t)
                break
            rows.append(s.read())
            times.append((k + 1) * step)
    finally:
        messages = list(s.messages)
        s.close()
    outputs = {key: np.array([r[key] for r in rows]) for key in rows[0]}
    return Run(outputs, np.array(times), failed, messages)


def max_relative_difference(a: Run, b: Run) -> dict[str, float]:
    """Per output: the largest difference over the run, relative to a's peak-to-peak."""
    result = {}
    for name, values in a.outputs.items():
        other = b.outputs[name]
        assert values.shape == other.shape, name
        scale = np.ptp(values) or max(abs(values).max(), 1.0)
        result[name] = float(np.max(np.abs(values - other)) / scale) if math.isfinite(scale) else math.inf
    return result
