"""The guarded pythonfmu slave that every FMU of this project derives from.

Failures are reported, never silent:
- every refusal is logged through the FMI logger and, because pythonfmu
  drops log messages while the host has logging off, also printed on stderr
  (unless ROTORBEARING_FMU_QUIET=1);
- the call then fails: pythonfmu 0.7 maps any Python exception to
  fmi2Fatal (it has no way to return fmi2Error), so the host sees the
  failure at once, e.g. fmpy raises and ``fmpy simulate`` exits non-zero.

pythonfmu 0.7 runs a slave's script once more at every instantiation, in the
module's globals, and then releases one reference to those globals that it
never took: a script whose functions do not keep the dict alive (a slave that
only names its interface and its run) would see it freed under it, and the
next instantiation fail.  Each slave class, as it is made, takes the one
reference that will be released (``_SLAVE_GLOBALS``).

pythonfmu also releases its references to the instance, its class and its
log list when it catches an exception, and releases them again in
fmi2FreeInstance: the instance would be freed under the host's feet.  So
``_refuse`` first takes one extra reference to each of the three; the
instance then stays valid, a host may go on (read outputs, retry, free it)
and nothing leaks.

A bad value set by the host is refused and not stored.  A failed
initialization or a diverged step is a fault: it sticks until fmi2Reset.

A restored FMU state is checked as the setters check values, and for its
phase, fault and time, before it is used; the model then checks its own part
(``_restore_model_state`` raises ValueError).  A state that fails leaves the
instance as it was.

Subclasses name their model's ``INTERFACE`` (a module of the core's ``interface``: its
variables, value references, description and default experiment) and implement
``_initialize``, ``_step``, ``_model_state`` / ``_restore_model_state``, and
``_step_problem`` where a step can be too long to take.

A model whose compiled step writes its outputs into an array binds it
(``_bind_outputs``) and says when a step wrote it (``_outputs_written``):
copying some forty values into the dict each step would cost more than the
step, so getReal reads them from the array and the dict catches up only
when something else reads it (``_sync``, before every other entry point).
"""
from __future__ import annotations

import ctypes
import functools
import json
import math
import os
import sys

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.default_experiment import DefaultExperiment  # noqa: F401  (the slaves take it from here)
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from . import __version__, fmi_exit_guard
from .stepping import MAX_STEP_COUNT, restored_floats, step_count_problem
from .interface.variables import AUTHOR, CALCULATED_PARAMETER, INPUT, OUTPUT, PARAMETER, Variable

STATE_FORMAT = "rotorbearing-fmu-state"
STATE_VERSION = 1
#: the range of an FMI 2.0 Integer
INT32_RANGE = (-2**31, 2**31 - 1)

#: Set to 1 to keep error messages off stderr (e.g. a master that logs them itself).
QUIET_ENV = "ROTORBEARING_FMU_QUIET"

#: one reference to a slave module's globals per class made in them (see the module's docstring)
_SLAVE_GLOBALS = []
_CAUSALITY = {PARAMETER: Fmi2Causality.parameter, CALCULATED_PARAMETER: Fmi2Causality.calculatedParameter,
              INPUT: Fmi2Causality.input, OUTPUT: Fmi2Causality.output}


class StepRefused(Exception):
    """Raised inside a step or initialization to refuse it with a message."""


class FMUError(Exception):
    """What the FMU raises into pythonfmu (which turns it into fmi2Fatal)."""


def _entry_point(method):
    """Wrap a method that pythonfmu calls: any failure becomes a refusal."""
    @functools.wraps(method)
    def guarded(self, *args):
        try:
            self._sync()
            return method(self, *args)
        except FMUError:
            raise
        except Exception as error:   # a bug of ours: still a clear message, still safe
            self._bug(method.__name__, error)
    return guarded


class GuardedSlave(Fmi2Slave):
    INTERFACE = None                      # the model's module of the core's interface package
    VARIABLES: tuple[Variable, ...] = ()  # the interface's, in value-reference order
    author = AUTHOR
    version = __version__

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        module = sys.modules.get(cls.__module__)
        if module is not None:
            _SLAVE_GLOBALS.append(vars(module))     # the reference pythonfmu's findClass releases
        if cls.INTERFACE is not None:
            interface = cls.INTERFACE
            cls.VARIABLES, cls.ARRAY_OUTPUTS = interface.VARIABLES, interface.ARRAY_OUTPUTS
            cls.description = interface.DESCRIPTION
            start, stop, step = interface.DEFAULT_EXPERIMENT
            cls.default_experiment = DefaultExperiment(start_time=start, stop_time=stop, step_size=step)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # cheap: pythonfmu instantiates the class at build time too
        self._spec = {v.name: v for v in self.VARIABLES}
        self._resolved = {}
        self._reads = {}                    # getReal's value references -> (names, indices in the bound array)
        self._bound_names = ()              # outputs the model writes into self._bound (see _bind_outputs)
        self._bound = None
        self._bound_integers = ()           # the Integer ones among them (the array holds them as floats)
        self._stale = False                 # the bound array is newer than self._values
        self._values = {v.name: (int(v.start) if v.integer else float(v.start)) for v in self.VARIABLES}
        self._phase = "instantiated"        # -> "initialization" -> "stepping"
        self._fault = None                  # first model fault, sticks until reset
        self._start_time = 0.0
        self._time_base = 0.0               # time = _time_base + _n_steps * _step_size
        self._n_steps = 0
        self._step_size = 0.0
        for var in self.VARIABLES:
            self._register(var)
        fmi_exit_guard.guard(self.resources, type(self).__name__)

    # -- variables ----------------------------------------------------------
    def _register(self, var: Variable):
        kind = Integer if var.integer else Real
        kwargs = dict(causality=_CAUSALITY[var.causality], description=var.description,
                      getter=lambda name=var.name: self._value(name),
                      setter=lambda value, v=var: self._set(v, value))
        if var.causality == PARAMETER:
            kwargs.update(variability=Fmi2Variability.fixed, initial=Fmi2Initial.exact)
        elif var.causality == CALCULATED_PARAMETER:
            kwargs.update(variability=Fmi2Variability.fixed, initial=Fmi2Initial.calculated)
        elif var.causality == INPUT:
            kwargs.update(variability=Fmi2Variability.discrete if var.integer else Fmi2Variability.continuous)
        else:
            kwargs.update(variability=Fmi2Variability.discrete if var.integer else Fmi2Variability.continuous,
                          initial=Fmi2Initial.calculated)
        variable = kind(var.name, **kwargs)
        # the lock's reference, not pythonfmu's count of those registered so far (a new variable may leave
        # a gap where FMI 3.0's arrays are)
        variable.value_reference = self.INTERFACE.REFERENCES.of(var.name)
        self.vars[variable.value_reference] = variable

    def _set(self, var: Variable, value):
        self._values[var.name] = self._accepted(var, value)

    def _value(self, name):
        self._sync()
        return self._values[name]

    # -- outputs written in place by a compiled step --------------------------
    def _bind_outputs(self, names, array):
        """The outputs ``names`` are ``array``'s values from now on (written in place)."""
        self._sync()
        self._bound_names, self._bound = tuple(names), array
        self._bound_integers = tuple(name for name in names if self._spec[name].integer)
        self._reads = {}
        self._load_bound()

    def _outputs_written(self):
        self._stale = True

    def _sync(self):
        """Bring the dict up to the bound array."""
        if self._stale:
            self._stale = False
            values = self._values
            values.update(zip(self._bound_names, self._bound.tolist()))
            for name in self._bound_integers:
                values[name] = int(values[name])

    def _load_bound(self):
        """Bring the bound array to the dict (after the dict was set as a whole)."""
        self._stale = False
        if self._bound is not None:
            values = self._values
            self._bound[:] = [values[name] for name in self._bound_names]

    def _accepted(self, var: Variable, value):
        """``value`` as it will be stored, or a refusal naming the variable."""
        if var.causality == OUTPUT:
            self._refuse(f"{var.name} is an output and cannot be set (value {value!r} refused)")
        if var.causality == CALCULATED_PARAMETER:
            self._refuse(f"{var.name} is a calculated parameter and cannot be set (value {value!r} refused)")
        if var.causality == PARAMETER and self._phase == "stepping":
            self._refuse(f"{var.name} is a fixed parameter and cannot be set after initialization "
                         f"(value {value!r} refused; it stays {self._values[var.name]!r})")
        problem = value_problem(var, value)
        if problem is not None:
            self._refuse(problem)
        return int(value) if var.integer else float(value)

    def _set_outputs(self, **values):
        self._values.update(values)

    # value references come from the host: unknown ones are refused
    def _names(self, vrs, kind):
        key = (tuple(vrs), kind)
        names = self._resolved.get(key)      # a host asks for the same lists every step
        if names is None:
            names = self._resolved[key] = self._resolve(vrs, kind)
        return names

    def _resolve(self, vrs, kind):
        names = []
        for vr in vrs:
            var = self.vars.get(vr)
            if var is None:
                self._refuse(f"value reference {vr} is not a variable of {self.modelName}")
            if not isinstance(var, kind):
                self._refuse(f"value reference {vr} ({var.name}, a {type(var).__name__}) is not a variable of "
                             f"type {kind.__name__ if kind is not type(None) else 'Boolean or String'}")
            names.append(var.name)
        return names

    def get_real(self, vrs):   # guarded inline: this is on every step's path
        try:
            key = tuple(vrs)
            read = self._reads.get(key)
            if read is None:
                read = self._reads[key] = self._read_plan(vrs)
            names, at = read
            if self._stale:
                if at is not None:         # all in the bound array: read there, the dict can wait
                    item = self._bound.item
                    return [item(i) for i in at]
                self._sync()
            values = self._values
            return [values[name] for name in names]
        except FMUError:
            raise
        except Exception as error:
            self._bug("get_real", error)

    def _read_plan(self, vrs):
        names = self._names(vrs, Real)
        index = {name: i for i, name in enumerate(self._bound_names)}
        return names, (tuple(index[name] for name in names) if all(name in index for name in names) else None)

    @_entry_point
    def get_integer(self, vrs):
        values = self._values
        return [values[name] for name in self._names(vrs, Integer)]

    def _set_many(self, vrs, values, kind):
        names = self._names(vrs, kind)
        spec = self._spec
        # all or nothing: check every value before storing any
        accepted = [self._accepted(spec[name], value) for name, value in zip(names, values)]
        self._values.update(zip(names, accepted))
        if self._phase == "stepping" and self._fault is None:
            try:
                self._inputs_changed()
            except (StepRefused, ValueError, ArithmeticError) as error:
                self._refuse(str(error))

    def set_real(self, vrs, values):   # guarded inline: this is on every step's path
        try:
            self._set_many(vrs, values, Real)
        except FMUError:
            raise
        except Exception as error:
            self._bug("set_real", error)

    @_entry_point
    def set_integer(self, vrs, values):
        self._set_many(vrs, values, Integer)

    # there are no Boolean or String variables: any reference is refused
    @_entry_point
    def get_boolean(self, vrs):
        return [False] * len(self._names(vrs, type(None)))

    @_entry_point
    def get_string(self, vrs):
        return [""] * len(self._names(vrs, type(None)))

    @_entry_point
    def set_boolean(self, vrs, values):
        self._names(vrs, type(None))

    @_entry_point
    def set_string(self, vrs, values):
        self._names(vrs, type(None))

    # -- messages -----------------------------------------------------------
    def _fail(self, message: str):
        """Record a model fault (sticky until reset) and refuse the call."""
        if self._fault is None:
            self._fault = message
        self._refuse(message)

    def _bug(self, where: str, error: Exception):
        self._refuse(f"{where} failed: {type(error).__name__}: {error}")

    def _refuse(self, message: str):
        """Report ``message`` and fail the current FMI call (see the module doc)."""
        self._report(message)
        for obj in (self, type(self), self.log_queue):
            ctypes.pythonapi.Py_IncRef(ctypes.py_object(obj))
        raise FMUError(message)

    def _report(self, message: str, status=Fmi2Status.error):
        # the FMI logger takes a printf format: a literal % must be doubled
        self.log(message.replace("%", "%%"), status)
        if os.environ.get(QUIET_ENV, "0") in ("", "0"):
            print(f"{self.modelName} '{self.instance_name}': {message}", file=sys.stderr, flush=True)

    # -- lifecycle ----------------------------------------------------------
    @_entry_point
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        start_time = float(start_time)
        if not math.isfinite(start_time):
            self._refuse(f"startTime = {start_time!r} is not allowed: must be finite [s]")
        self._start_time = self._time_base = start_time

    @_entry_point
    def enter_initialization_mode(self):
        self._phase = "initialization"

    @_entry_point
    def exit_initialization_mode(self):
        self._phase = "stepping"
        try:
            self._initialize()
        except (StepRefused, ValueError) as error:
            self._fail(str(error))

    @property
    def time(self) -> float:
        return self._time_base + self._n_steps * self._step_size

    def do_step(self, current_time, step_size):   # guarded inline: the hottest entry point
        try:
            return self._do_step(current_time, step_size)
        except FMUError:
            raise
        except Exception as error:
            self._bug("do_step", error)

    def _do_step(self, current_time, step_size):
        if self._fault is not None:
            self._refuse(f"doStep at t = {current_time!r} s refused: {self._fault}")
        if self._phase != "stepping":
            self._refuse("doStep refused: the FMU is not initialized (call exitInitializationMode first)")
        if not (math.isfinite(step_size) and step_size > 0.0):
            self._refuse(f"doStep refused: communicationStepSize = {step_size!r} is not allowed: "
                         f"must be a finite number > 0 [s]")
        now = self.time
        if not (math.isfinite(current_time) and abs(current_time - now) <= 1e-9 * max(1.0, abs(now))):
            self._refuse(f"doStep refused: currentCommunicationPoint = {current_time!r} s, but the "
                         f"FMU is at t = {now!r} s")
        if not math.isfinite(now + step_size):
            self._refuse(f"doStep refused: communicationStepSize = {step_size!r} s would take the time past "
                         f"the largest finite number")
        problem = self._step_problem(step_size)
        if problem is not None:          # refused before anything changed: no fault
            self._refuse(f"doStep refused: {problem}")
        try:
            self._step(step_size)
        except (StepRefused, ValueError, ArithmeticError) as error:
            self._fail(f"doStep from t = {current_time!r} s: {error}")
        if step_size != self._step_size:
            self._time_base, self._n_steps, self._step_size = now, 0, step_size
        self._n_steps += 1
        return True

    # -- FMU state ----------------------------------------------------------
    @_entry_point
    def _get_fmu_state(self):
        return {"values": dict(self._values), "phase": self._phase, "fault": self._fault,
                "start_time": self._start_time, "time_base": self._time_base,
                "n_steps": self._n_steps, "step_size": self._step_size,
                "model": self._model_state()}

    @_entry_point
    def _set_fmu_state(self, state):
        problem = _state_problem(state, self._spec, self._values)
        if problem is None:
            backup = self._get_fmu_state()
            try:
                self._apply_state(state)
            except Exception as error:      # the model's part is not valid: back to where it was
                self._apply_state(backup)
                problem = str(error) if isinstance(error, ValueError) else \
                    f"the state's model data is not valid ({type(error).__name__}: {error})"
        if problem is not None:
            self._refuse(f"setFMUstate refused: {problem}")

    def _apply_state(self, state):
        self._stale = False                 # the state's values replace the bound array's
        self._values = dict(state["values"])
        self._phase, self._fault = state["phase"], state["fault"]
        self._start_time, self._time_base = state["start_time"], state["time_base"]
        self._n_steps, self._step_size = state["n_steps"], state["step_size"]
        self._restore_model_state(state["model"])
        self._load_bound()

    def _model_data(self, data, fields):
        """The model's part of a restored state, checked: present as its phase says, with exactly
        ``fields`` (ValueError otherwise); None where the state has no model."""
        self._check_model_presence(data is not None)
        if data is not None and (not isinstance(data, dict) or set(data) != set(fields)):
            raise ValueError("the state's model data is not valid")
        return data

    def _restored_inputs(self, data, names) -> tuple:
        """A restored state's held inputs ``names``, each checked against its range (ValueError)."""
        inputs = restored_floats(data, len(names), "the state's inputs are not valid")
        for name, value in zip(names, inputs):
            problem = value_problem(self._spec[name], value)
            if problem is not None:
                raise ValueError(f"the state's {problem}")
        return tuple(inputs)

    def _check_model_presence(self, present: bool):
        """For ``_restore_model_state``: a model exists once initialized, always unless initialization failed."""
        initialized = self._phase == "stepping"
        if (present and not initialized) or (not present and initialized and self._fault is None):
            raise ValueError("the state's model does not match its phase")

    @classmethod
    def _fmu_state_to_bytes(cls, state) -> bytes:
        # JSON, not pickle: bytes from outside are data, never code.  Python's
        # float repr round-trips, so a restored state is bit-identical.
        return json.dumps({"format": STATE_FORMAT, "version": STATE_VERSION, "model": cls.__name__,
                           "state": state}, allow_nan=False).encode("utf-8")

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes):
        try:
            document = json.loads(bytes(data).decode("utf-8"))
            if not isinstance(document, dict) or document.get("format") != STATE_FORMAT:
                raise ValueError("not an FMU state of this project")
            if document.get("version") != STATE_VERSION or document.get("model") != cls.__name__:
                raise ValueError(f"state of {document.get('model')!r} version {document.get('version')!r}, "
                                 f"expected {cls.__name__!r} version {STATE_VERSION}")
            return document["state"]
        except Exception as error:
            # handed to _set_fmu_state, which refuses it with this message
            return {"invalid": f"the serialized state cannot be read: {error}"}

    # -- hooks for subclasses ----------------------------------------------
    def _initialize(self):
        raise NotImplementedError

    def _step(self, step_size: float):
        raise NotImplementedError

    def _inputs_changed(self):
        """Recompute outputs that depend directly on inputs (feedthrough)."""

    def _step_problem(self, step_size: float) -> str | None:
        """Why a step of ``step_size`` cannot be taken at all (it is refused, no fault), or None."""
        return None

    def _model_state(self):
        return None

    def _restore_model_state(self, data):
        pass


_UNCHECKED = object()


class RunSlave(GuardedSlave):
    """A thin adapter over a rotor model's FMU run, ``RUN`` (the core's ``<model>.fmu_run``'s run class):
    the run is made at initialization from the values by name, takes each doStep in solver steps (a
    step of more than its max_solver_steps_per_step is refused), writes its outputs into the array
    bound here, and is what the FMU state saves and restores."""
    RUN = None

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._run = None
        self._step_problems = {}

    def _initialize(self):
        values = self._values
        self._run = run = self.RUN.from_values(values)
        self._step_problems = {}
        values.update(run.calculated())
        values.update(run.start_outputs())
        self._bind_outputs(run.OUTPUTS, run.outputs)

    def _step_problem(self, step_size):
        problem = self._step_problems.get(step_size, _UNCHECKED)    # a host keeps to one or a few step sizes
        if problem is _UNCHECKED:
            p = self._run.params
            problem = self._step_problems[step_size] = step_count_problem(
                step_size, p.solver_step, p.max_solver_steps_per_step, "communicationStepSize")
        return problem

    def _step(self, step_size):
        run, values = self._run, self._values
        if run.set_conditions(run.read_conditions(values)):
            values.update(run.operating_point())
        warnings = run.step(step_size, run.read_inputs(values), values["accumulate_interval"] != 0)
        self._outputs_written()
        for message in warnings:
            self.log(message.replace("%", "%%"), Fmi2Status.warning)

    def _model_state(self):
        return None if self._run is None else self._run.saved()

    def _restore_model_state(self, data):
        """The run's part of a restored state, each field checked (ValueError) as the native model's
        model_restored checks it: the held inputs against their ranges here, the rest by the run."""
        if self._model_data(data, self.RUN.SAVED) is None:
            self._run = None
            return
        inputs = self._restored_inputs(data["inputs"], self.RUN.INPUTS)
        interval_values = {name: self._values[name] for name in self.RUN.INTERVAL_OUTPUTS}    # the restored ones
        self._initialize()   # parameters come from the restored values, checked as at initialization
        self._values.update(interval_values)
        self._run.restore(data, inputs)
        self._values.update(self._run.state_outputs())


def value_problem(var: Variable, value) -> str | None:
    """Why ``value`` cannot be stored in ``var`` (given by a setter or a restored state), or None."""
    if var.integer:
        if isinstance(value, bool) or not isinstance(value, int):
            return f"{var.name} = {value!r} is not allowed: must be an integer"
        if not INT32_RANGE[0] <= value <= INT32_RANGE[1]:
            return f"{var.name} = {value!r} is not allowed: must be a 32-bit integer"
        if var.bounds is not None and not var.bounds[0] <= value <= var.bounds[1]:
            return f"{var.name} = {value!r} is not allowed: must be an integer in [{var.bounds[0]}, {var.bounds[1]}]"
        return None
    if not (type(value) is float and value - value == 0.0):    # the fast path: a finite float
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return f"{var.name} = {value!r} is not allowed: must be a finite number [{var.unit}]"
    if var.bounds is not None and not var.bounds[0] <= value <= var.bounds[1]:
        return f"{var.name} = {value!r} is not allowed: must be in [{var.bounds[0]:g}, {var.bounds[1]:g}] [{var.unit}]"
    return None


def _state_problem(state, spec, values) -> str | None:
    """Why ``state`` cannot be restored into an instance with ``values`` (of the variables ``spec``), or
    None: every value as the setters check it, then the phase, fault and time (the model's own part is
    checked by the model's restore)."""
    if not isinstance(state, dict):
        return "not a state of this FMU"
    if "invalid" in state:
        return state["invalid"]
    expected = {"values", "phase", "fault", "start_time", "time_base", "n_steps", "step_size", "model"}
    if set(state) != expected:
        return "the state's fields do not match this FMU"
    stored = state["values"]
    if not isinstance(stored, dict) or set(stored) != set(values):
        return "the state's variables do not match this FMU"
    for name, value in stored.items():
        if type(value) is not type(values[name]):
            return f"the state's value of {name} is not valid: {value!r}"
        problem = value_problem(spec[name], value)
        if problem is not None:
            return f"the state's {problem}"
    phase, fault, n_steps = state["phase"], state["fault"], state["n_steps"]
    if phase not in ("instantiated", "initialization", "stepping"):
        return "the state's phase is not valid"
    if not (fault is None or isinstance(fault, str)) or (fault is not None and phase != "stepping"):
        return "the state's fault is not valid"
    if type(n_steps) is not int or not 0 <= n_steps <= MAX_STEP_COUNT or (n_steps > 0 and phase != "stepping"):
        return "the state's step count is not valid"
    for name in ("start_time", "time_base", "step_size"):
        if not isinstance(state[name], float) or not math.isfinite(state[name]):
            return f"the state's {name} is not valid"
    step_size = state["step_size"]
    if step_size < 0.0 or (n_steps > 0 and step_size == 0.0) \
            or not math.isfinite(state["time_base"] + n_steps * step_size):
        return "the state's time is not valid"
    return None
