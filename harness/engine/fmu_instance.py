"""One FMU instance in the master: fmpy's FMU2Slave with the master's needs.

- log messages are captured per instance (through fmpy's printf proxy) and
  passed to Python's ``logging``; a failed call becomes ``FMUCallError``
  carrying what the FMU said;
- value references are resolved once, and each batch of values is read or
  written with one FMI call into preallocated ctypes buffers (no Python
  objects per value per step);
- ``close`` (or leaving the ``with`` block) always terminates and frees.
"""
from __future__ import annotations

import ctypes
import logging
import time
from dataclasses import dataclass

import numpy as np
from fmpy.fmi1 import FMICallException, calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from harness.engine import fmu_cache
from harness.errors import FMUCallError, UserError

log = logging.getLogger("harness.fmu")
STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]


@dataclass(frozen=True)
class VariableInfo:
    name: str
    value_reference: int
    type: str            # "Real" or "Integer" (others are not used by the master)
    causality: str
    variability: str
    feedthrough: bool    # an output that depends directly on inputs


#: the open instances by instance name: fmpy's printf proxy keeps one Python
#: logger for the whole process, so messages are routed by the instance name
_LIVE: dict[str, "FMUInstance"] = {}
_CALLBACKS = None


def _route(component, instance, status, category, message):
    target = _LIVE.get(instance.decode("utf-8", "replace") if instance else "")
    text = message.decode("utf-8", "replace") if message else ""
    if target is not None:
        target._log(status, text)
    else:
        log.warning("[%s] %s", instance, text)


_LOGGER = fmi2CallbackLoggerTYPE(_route)


def _callbacks():
    """The callbacks of a new instance, with the harness's logger registered (again) in fmpy's
    proxy: it keeps the latest logger registered in the process, and another user of fmpy in it
    (a script, a test) may have registered its own since, which would then receive, or once
    freed crash on, the harness's messages."""
    global _CALLBACKS
    if _CALLBACKS is None:
        callbacks = fmi2CallbackFunctions()
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        _CALLBACKS = callbacks
    _CALLBACKS.logger = _LOGGER      # the proxy takes the logger it finds here, and puts itself there
    try:   # fmpy's C proxy formats the printf-style message before it reaches Python
        from fmpy.logging import addLoggerProxy
        addLoggerProxy(ctypes.byref(_CALLBACKS))
    except Exception:
        pass
    return _CALLBACKS


class Batch:
    """A fixed list of variables of one type, read or written in one call."""

    def __init__(self, fmu, infos, kind):
        self.fmu, self.kind, self.infos = fmu, kind, list(infos)
        n = len(self.infos)
        self._vr = (ctypes.c_uint * n)(*[i.value_reference for i in self.infos])
        ctype = ctypes.c_double if kind == "Real" else ctypes.c_int
        self._buffer = (ctype * n)()
        self.values = np.frombuffer(self._buffer, dtype=np.float64 if kind == "Real" else np.int32)
        self._n = n
        self._get, self._set = "fmi2Get" + kind, "fmi2Set" + kind

    def read(self) -> np.ndarray:
        if self._n:
            self.fmu.raw(self._get, self._vr, self._n, self._buffer)
        return self.values

    def write(self, values) -> None:
        self.values[:] = values
        self.write_buffer()

    def write_buffer(self) -> None:
        """Send what ``values`` holds now."""
        if self._n:
            self.fmu.raw(self._set, self._vr, self._n, self._buffer)


class FMUDescription:
    """What the master knows of an FMU before loading it: its variables (another engine runs on this)."""

    def __init__(self, path, name: str):
        self.name = name
        self.path = str(path)
        try:
            self.key = fmu_cache.digest(self.path)
            self.model_description = fmu_cache.model_description(self.path, self.key)
        except Exception as error:
            raise UserError(f"{name}: {self.path} is not a readable FMU: {error}") from None
        md = self.model_description
        if md.coSimulation is None:
            raise UserError(f"{name}: {self.path} is not a co-simulation FMU")
        feedthrough = {u.variable.name for u in md.outputs if u.dependencies}
        self.variables = {
            v.name: VariableInfo(v.name, v.valueReference, v.type, v.causality, v.variability,
                                 v.name in feedthrough)
            for v in md.modelVariables}

    def info(self, name: str) -> VariableInfo:
        try:
            return self.variables[name]
        except KeyError:
            raise UserError(f"{self.name} has no variable {name!r}") from None


class FMUInstance(FMUDescription):
    def __init__(self, path, instance_name: str):
        # the name routes the FMU's messages: keep it unique among the open instances
        base, k = instance_name, 1
        while instance_name in _LIVE:
            k += 1
            instance_name = f"{base}#{k}"
        super().__init__(path, instance_name)
        md, key = self.model_description, self.key
        self.messages: list[tuple[int, str]] = []
        self.timed, self.call_time = False, 0.0      # benchmarks: time spent inside the FMU's calls
        self._unpacked = None
        self.slave = None
        self._initialized = False
        try:
            self._unpacked = fmu_cache.acquire(self.path, key, md.coSimulation.canBeInstantiatedOnlyOncePerProcess,
                                               prefix=f"fmu-{instance_name}-")
            self.slave = FMU2Slave(guid=md.guid, unzipDirectory=str(self._unpacked.directory),
                                   modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
            self._callbacks = self._make_callbacks()
            self.call("instantiate", self.slave.instantiate, loggingOn=True, callbacks=self._callbacks)
            self._raw = {name: self.slave._functions[name] for name in
                         ("fmi2GetReal", "fmi2GetInteger", "fmi2SetReal", "fmi2SetInteger", "fmi2DoStep")}
        except BaseException:
            self.close()
            raise

    # -- messages ---------------------------------------------------------------
    def _make_callbacks(self):
        _LIVE[self.name] = self
        return _callbacks()

    def _log(self, status: int, text: str):
        self.messages.append((status, text))
        # errors end in a failed call, whose FMUCallError carries them: shown with -v only
        level = logging.WARNING if status in (1, 2) else logging.INFO if status >= 3 else logging.DEBUG
        log.log(level, "%s [%s] %s", self.name, STATUS[status] if 0 <= status < 6 else status, text)

    def call(self, what: str, function, *args, **kwargs):
        """Call an FMI function; a failure raises FMUCallError with the FMU's messages."""
        start = len(self.messages)
        try:
            return function(*args, **kwargs)
        except FMICallException as error:
            self._failed(what, error.status, start)
        except Exception as error:
            if self.slave is None or isinstance(error, (UserError, FMUCallError)):
                raise
            raise FMUCallError(f"{self.name}: {what} failed: {error}") from None

    def raw(self, function: str, *args):
        """Call an FMI function straight through ctypes (the per-step path):
        fmpy's wrapper costs microseconds a call; the status is checked here."""
        if self.timed:
            start = time.perf_counter()
            status = self._raw[function](self.slave.component, *args)
            self.call_time += time.perf_counter() - start
        else:
            status = self._raw[function](self.slave.component, *args)
        if status > 1:
            self._failed(function[4:], status)

    def _failed(self, what: str, status: int, start: int | None = None):
        said = [m for s, m in self.messages[start or 0:] if s >= 2] if start is not None else []
        said = said or [m for s, m in self.messages[-3:] if s >= 2]
        reason = said[0] if said else f"status {STATUS[status]}, no message"
        raise FMUCallError(f"{self.name}: {what} failed: {reason}")

    # -- variables ----------------------------------------------------------------
    def batch(self, names, kind) -> Batch:
        return Batch(self, [self.info(n) for n in names], kind)

    def set_value(self, name: str, value) -> None:
        info = self.info(name)
        if info.type not in ("Real", "Integer"):
            raise UserError(f"{self.name}.{name} is of type {info.type}; only Real and Integer can be set")
        if info.type == "Integer":
            if isinstance(value, bool) or not float(value).is_integer() or not -2 ** 31 <= value < 2 ** 31:
                raise UserError(f"{self.name}.{name} = {value!r} is not allowed: it is a (32-bit) Integer")
            value = int(value)
        self.batch([name], info.type).write([value])

    # -- lifecycle ----------------------------------------------------------------
    def setup(self, start_time: float, stop_time: float | None):
        self.call("setupExperiment", self.slave.setupExperiment, startTime=start_time, stopTime=stop_time)
        self.call("enterInitializationMode", self.slave.enterInitializationMode)

    def exit_initialization(self):
        self.call("exitInitializationMode", self.slave.exitInitializationMode)
        self._initialized = True

    def do_step(self, t: float, h: float):
        self.raw("fmi2DoStep", t, h, 1)

    # -- the compiled step loop's view ------------------------------------------------
    @property
    def component_address(self) -> int:
        return self.slave.component

    def function_address(self, function: str) -> int:
        """The address of the loaded library's FMI function ``function``."""
        return ctypes.cast(self._raw[function], ctypes.c_void_p).value

    def close(self):
        """Terminate (if initialized) and free; never raises."""
        if self.slave is not None:
            if self._initialized:
                try:
                    self.slave.terminate()
                except Exception as error:
                    log.debug("%s: terminate failed: %s", self.name, error)
            try:
                if self.slave.component is not None:
                    self.slave.freeInstance()
                else:
                    self.slave.freeLibrary()
            except Exception as error:
                log.debug("%s: freeInstance failed: %s", self.name, error)
            self.slave = None
        if _LIVE.get(self.name) is self:
            del _LIVE[self.name]
        if self._unpacked is not None:
            fmu_cache.release(self._unpacked)
            self._unpacked = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
