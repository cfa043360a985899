"""FMU states from outside are checked before use: a changed value with its checksum recomputed
(which any host can do) is refused as the setters would refuse the value, and so is a state
whose phase, fault, time or model part does not hold together; a refused state leaves the
instance as it was.  By deserialize and by set, in both native APIs and in the pythonfmu FMU
(whose state is JSON), with the same words where both have the same field.  Deserialize reuses
a state given to it, as getFMUstate does."""
import json
import math
import struct

import pytest
from fmpy.fmi1 import FMICallException

from stepping import Stepper

HEADER = 64                   # instance.c's StateHeader: magic[16], version, data_size, model[32], checksum
CHECKSUM_AT = 56
FAULT_SIZE = 1024             # instance.h's MESSAGE_SIZE


def fnv1a(data: bytes) -> int:
    value = 1469598103934665603
    for byte in data:
        value = ((value ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return value


class NativeState:
    """The bytes of a serialized native state, laid out as instance.h's InstanceData."""

    def __init__(self, blob: bytes, n_variables: int):
        self.data, self.n = bytearray(blob), n_variables
        base = HEADER + 8 * n_variables
        self.phase, self.faulted, self.fault = base, base + 4, base + 8
        self.start_time = base + 8 + FAULT_SIZE
        self.time_base, self.n_steps, self.step_size = self.start_time + 8, self.start_time + 16, self.start_time + 24
        self.model = self.start_time + 32             # ModelData: int initialized first
        self.n_balls = self.model + 80                # RotorBearing: RbBearing's 9 doubles, then n_balls
        self.clearance = self.model + 24              # RbBearing's third double: the kept operating clearance

    def put(self, offset, fmt, value):
        struct.pack_into(fmt, self.data, offset, value)
        return self

    def get(self, offset, fmt):
        return struct.unpack_from(fmt, self.data, offset)[0]

    def value(self, vr, value):
        return self.put(HEADER + 8 * vr, "<d", value)

    def forged(self) -> bytes:
        """The bytes with their checksum recomputed."""
        struct.pack_into("<Q", self.data, CHECKSUM_AT, fnv1a(bytes(self.data[HEADER:])))
        return bytes(self.data)


def native_path(fmu_dir, version, name="RotorBearing"):
    return fmu_dir / "native" / version / f"{name}.fmu"


def started(path, starts=None, steps=20):
    s = Stepper(path, {"n_balls": 9, **(starts or {})})
    for _ in range(steps):
        s.step(1e-4)
    return s


def scalar_references(s):
    """name -> index into InstanceData.values (FMI 3.0: the value references without the arrays and time)."""
    return {v.name: v.valueReference for v in s.md.modelVariables if not v.dimensions and v.name != "time"}


def layout(s, blob):
    refs = scalar_references(s)
    state = NativeState(blob, max(refs.values()) + 1)     # indexed by reference: FMI 3.0's own leave gaps
    # the layout holds: the values, the time and the model's own fields where the test expects them
    assert state.get(HEADER + 8 * refs["x"], "<d") == s.get("x")
    assert (state.get(state.phase, "<i"), state.get(state.faulted, "<i")) == (3, 0)     # PHASE_STEPPING
    assert (state.get(state.step_size, "<d"), state.get(state.n_steps, "<q")) == (1e-4, 20)
    assert (state.get(state.model, "<i"), state.get(state.n_balls, "<i")) == (1, 9)
    return state, refs


#: name -> (how the state is forged, the refusal's words after "refused: ")
FORGERIES = {
    "not initialized, 5000 balls": (lambda st, r: st.put(st.model, "<i", 0).put(st.n_balls, "<i", 5000),
                                    "the state's model does not match its phase"),
    "huge solver_step": (lambda st, r: st.value(r["solver_step"], 1e300),
                         "solver_step = 1e+300 is not allowed: must be a finite number in [1e-09, 0.001] [s]"),
    "tiny solver_step": (lambda st, r: st.value(r["solver_step"], 5e-324),
                         "solver_step = 5e-324 is not allowed: must be a finite number in [1e-09, 0.001] [s]"),
    "5000 balls": (lambda st, r: st.value(r["n_balls"], 5000.0),
                   "n_balls = 5000 is not allowed: must be an integer in [1, 100]"),
    "input out of bounds": (lambda st, r: st.value(r["omega"], 1e9),
                            "the state's omega = 1000000000.0 is not allowed: must be in [-100000, 100000] [rad/s]"),
    "NaN output": (lambda st, r: st.value(r["energy_loss"], math.nan),
                   "the state's energy_loss = nan is not allowed: must be a finite number [J]"),
    "fractional integer": (lambda st, r: st.value(r["n_loaded_balls"], 2.5),
                           "the state's n_loaded_balls = 2.5 is not allowed: must be an integer"),
    "phase": (lambda st, r: st.put(st.phase, "<i", 99), "the state's phase is not valid"),
    "fault without its end": (lambda st, r: st.put(st.faulted, "<i", 1).put(st.fault, f"{FAULT_SIZE}s",
                                                                             b"x" * FAULT_SIZE),
                              "the state's fault is not valid"),
    "negative step count": (lambda st, r: st.put(st.n_steps, "<q", -1), "the state's step count is not valid"),
    "infinite time": (lambda st, r: st.put(st.time_base, "<d", math.inf), "the state's time is not valid"),
    "state beyond the displacement limit": (
        lambda st, r: st.value(r["x_start"], 0.0).value(r["y_start"], 0.0).value(r["displacement_limit"], 1e-9),
        "the state vector is not valid"),
    # a clearance no ring temperature gives (-1 m: every ball's load would overflow)
    "operating clearance": (lambda st, r: st.put(st.clearance, "<d", -1.0),
                            "the state's operating clearance or viscosity is not valid"),
}


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
@pytest.mark.parametrize("forgery", FORGERIES)
def test_a_forged_native_state_is_refused_by_deserialize_and_loses_nothing(forgery, version, fmu_dir):
    forge, words = FORGERIES[forgery]
    if version == "fmi3" and forgery == "5000 balls":     # structural: its setter checks the range, in any phase
        words = f"the state's {words}"
    s = started(native_path(fmu_dir, version))
    try:
        state, refs = layout(s, s.serialized_state())
        before = s.read()
        s.messages.clear()
        with pytest.raises(FMICallException):
            s.restore(forge(state, refs).forged(), s.time)
        assert s.messages == [f"deserializing the FMU state refused: {words}"]
        assert s.read() == before
        s.step(1e-4)                            # the instance goes on
        assert all(math.isfinite(v) for v in s.read().values())
    finally:
        s.close()


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_a_state_forged_in_memory_is_refused_by_set(version, fmu_dir):
    """The finding: initialized = 0 with 5000 balls read past the instance at the next doStep."""
    import ctypes
    s = started(native_path(fmu_dir, version))
    try:
        state, refs = layout(s, s.serialized_state())
        forged = FORGERIES["not initialized, 5000 balls"][0](state, refs).forged()[HEADER:]
        handle = s.fmu.getFMUState() if s.fmi3 else s.fmu.getFMUstate()
        ctypes.memmove(handle.value, forged, len(forged))
        with pytest.raises(FMICallException):
            (s.fmu.setFMUState if s.fmi3 else s.fmu.setFMUstate)(handle)
        assert s.messages[-1] == "setFMUstate refused: the state's model does not match its phase"
        (s.fmu.freeFMUState if s.fmi3 else s.fmu.freeFMUstate)(handle)
        s.step(1e-4)
    finally:
        s.close()


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_a_forged_motor_state_is_refused(version, fmu_dir):
    s = Stepper(native_path(fmu_dir, version, "MotorLoad"))
    try:
        s.step(1e-4)
        blob = s.serialized_state()
        refs = scalar_references(s)
        for name, value, words in (("inertia", 1e300, "inertia = 1e+300 is not allowed: must be a finite number in "
                                                      "[1e-09, 10] [kg.m2]"),
                                   ("solver_step", 1e300, "solver_step = 1e+300 is not allowed: must be a finite "
                                                          "number in [1e-09, 0.01] [s]")):
            s.messages.clear()
            with pytest.raises(FMICallException):
                s.restore(NativeState(blob, max(refs.values()) + 1).value(refs[name], value).forged(), s.time)
            assert s.messages == [f"deserializing the FMU state refused: {words}"]
        s.step(1e-4)
    finally:
        s.close()


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_deserialize_reuses_the_state_it_is_given(version, fmu_dir):
    s = started(native_path(fmu_dir, version))
    fmi = s.fmu
    get, set_, free = ((fmi.getFMUState, fmi.setFMUState, fmi.freeFMUState) if s.fmi3 else
                       (fmi.getFMUstate, fmi.setFMUstate, fmi.freeFMUstate))
    deserialize = fmi.deserializeFMUState if s.fmi3 else fmi.deSerializeFMUstate
    try:
        early = get()                           # a state of this FMU's, given back to be overwritten
        address = early.value
        for _ in range(5):
            s.step(1e-4)
        later, later_time, later_outputs = s.serialized_state(), s.time, s.read()
        assert deserialize(later, early).value == address
        altered = bytearray(later)
        altered[200] ^= 0xFF
        with pytest.raises(FMICallException):   # a refused one leaves it as it was
            deserialize(bytes(altered), early)
        assert early.value == address
        for _ in range(5):
            s.step(1e-4)
        set_(early)
        s.time = later_time
        assert s.read() == later_outputs
        free(early)
    finally:
        s.close()


# -- the pythonfmu FMU: its state is JSON -----------------------------------------------------
def json_forgery(change):
    def forge(blob):
        document = json.loads(blob)
        change(document["state"])
        return json.dumps(document).encode()
    return forge


def _set(key, value):
    def change(state):
        state["values"][key] = value
    return change


PYTHON_FORGERIES = {
    "huge solver_step": (_set("solver_step", 1e300), FORGERIES["huge solver_step"][1]),
    "5000 balls": (_set("n_balls", 5000), FORGERIES["5000 balls"][1]),
    "input out of bounds": (_set("omega", 1e9), FORGERIES["input out of bounds"][1]),
    "state beyond the displacement limit": (
        lambda st: st["values"].update(x_start=0.0, y_start=0.0, displacement_limit=1e-9),
        FORGERIES["state beyond the displacement limit"][1]),
    "integer out of 32 bits": (_set("n_loaded_balls", 2**40),
                               "the state's n_loaded_balls = 1099511627776 is not allowed: must be a 32-bit integer"),
    "model before initialization": (lambda st: st.update(phase="initialization"),
                                    "the state's step count is not valid"),
    "stepping without a model": (lambda st: st.update(model=None), "the state's model does not match its phase"),
    "input in the model's data": (lambda st: st["model"]["inputs"].__setitem__(0, 1e9),
                                  FORGERIES["input out of bounds"][1]),
    "negative energy": (lambda st: st["model"]["totals"].__setitem__(0, -1.0), "the state's totals are not valid"),
    "step count": (lambda st: st["model"].update(solver_steps=-3), "the state's step count is not valid"),
    "operating clearance": (lambda st: st["model"].update(clearance=-1.0), FORGERIES["operating clearance"][1]),
    "model data of another type": (lambda st: st["model"].update(state="x"), "the state vector is not valid"),
}


@pytest.mark.parametrize("forgery", PYTHON_FORGERIES)
def test_a_forged_pythonfmu_state_is_refused_and_loses_nothing(forgery, fmu_dir):
    change, words = PYTHON_FORGERIES[forgery]
    s = started(fmu_dir / "RotorBearing.fmu")
    try:
        before, blob = s.read(), s.serialized_state()
        s.messages.clear()
        with pytest.raises(FMICallException):
            s.restore(json_forgery(change)(blob), s.time)
        assert [m for m in s.messages if "refused" in m] == [f"setFMUstate refused: {words}"]
        assert s.read() == before
        s.restore(blob, s.time)                 # its own state is still taken
        s.step(1e-4)
        assert all(math.isfinite(v) for v in s.read().values())
    finally:
        s.close()


# -- TwoBearingRotor: its bearings' prefixed parameters, and a tilt beyond the displacement limit -----------
def _state_vector_at(state: NativeState, out: dict) -> int:
    """Where the native state's vector (two_bearing.STATE_NAMES) starts in its model part: found by its values."""
    vector = struct.pack("<8d", *(out[n] for n in ("x", "y", "vx", "vy", "tilt_x", "tilt_y", "tilt_rate_x",
                                                   "tilt_rate_y")))
    at = state.data.find(vector, state.model)      # the outputs hold the same values, before it
    assert at > state.model
    return at


def _tilted(st):
    st["model"]["state"][4] = 0.01          # tilt_x: bearing a's station 0.4 mm off, beyond displacement_limit


TWO_BEARING_FORGERIES = {
    "a bearing's parameter out of range": (
        lambda st, r, at: st.value(r["bearing_b.damping"], -1.0), _set("bearing_b.damping", -1.0),
        "bearing_b.damping = -1.0 is not allowed: must be a finite number in [0, 1e+07] [N.s/m]"),
    "a tilt beyond the displacement limit": (
        lambda st, r, at: st.put(at + 32, "<d", 0.01), _tilted, "the state vector is not valid"),
}


@pytest.mark.parametrize("flavour", ["fmi2", "fmi3", "pythonfmu"])
@pytest.mark.parametrize("forgery", TWO_BEARING_FORGERIES)
def test_a_forged_two_bearing_state_is_refused_with_the_same_words_in_both_flavours(forgery, flavour, fmu_dir):
    forge_native, forge_json, words = TWO_BEARING_FORGERIES[forgery]
    path = fmu_dir / "TwoBearingRotor.fmu" if flavour == "pythonfmu" else native_path(fmu_dir, flavour,
                                                                                        "TwoBearingRotor")
    s = Stepper(path, {"bearing_a.n_balls": 9, "tilt_x_start": 1e-5})
    try:
        for _ in range(20):
            s.step(1e-4)
        before, blob = s.read(), s.serialized_state()
        if flavour == "pythonfmu":
            forged, said = json_forgery(forge_json)(blob), f"setFMUstate refused: {words}"
        else:
            refs = scalar_references(s)
            state = NativeState(blob, max(refs.values()) + 1)
            forged = forge_native(state, refs, _state_vector_at(state, before)).forged()
            said = f"deserializing the FMU state refused: {words}"
        s.messages.clear()
        with pytest.raises(FMICallException):
            s.restore(forged, s.time)
        assert [m for m in s.messages if "refused" in m] == [said]
        assert s.read() == before
        s.step(1e-4)                            # the instance goes on
        assert all(math.isfinite(v) for v in s.read().values())
    finally:
        s.close()
