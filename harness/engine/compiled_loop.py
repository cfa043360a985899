"""The master's step loop compiled by numba: the same FMI calls as the Python
loop (``master._loop``), in the same order, on the same values, so the
results are equal bit for bit; only the Python between the calls is gone.

The loop calls each FMU's fmi2DoStep / fmi2Get* / fmi2Set* through the
addresses of the already-loaded library's functions (every pointer passed as
a 64-bit integer, which the 64-bit calling conventions pass as a pointer).
The per-step work is a small program of operations, resolved once from the
master's plans.  It runs in chunks of steps, so that Ctrl-C, the
progress bar and the profile inputs are taken between chunks.
"""
from __future__ import annotations

import ctypes
import time

import numpy as np

from rotorbearing._jit import JIT_DISABLED

# operations of the per-step program; a row is
# [op, function address, component address, vr offset, count, buffer offset, index offset, instance]
EXTERNAL, DO_STEP, GET_REAL, GET_INTEGER, SET_REAL, SET_INTEGER, EXTERNAL_INTEGER = range(7)
FUNCTION = {EXTERNAL: "fmi2SetReal", DO_STEP: "fmi2DoStep", GET_REAL: "fmi2GetReal",
            GET_INTEGER: "fmi2GetInteger", SET_REAL: "fmi2SetReal", SET_INTEGER: "fmi2SetInteger",
            EXTERNAL_INTEGER: "fmi2SetInteger"}
#: a chunk of steps lasts about this long [s]: the latency of Ctrl-C and of the progress bar
CHUNK_SECONDS = 0.05
AVAILABLE = not JIT_DISABLED and ctypes.sizeof(ctypes.c_void_p) == 8
#: loading the compiled loop costs a process 0.3 to 1 s once (numba's start); the Python loop
#: costs some 25 us a step more: a run of fewer steps in a process that has not loaded it runs in Python
WORTH_FROM_STEPS = 20_000
_loaded = False


def worth(n_steps: int) -> bool:
    """Whether a run of ``n_steps`` is faster in the compiled loop here and now."""
    return AVAILABLE and (_loaded or n_steps >= WORTH_FROM_STEPS)


def warm_up() -> None:
    """Load (or compile) the compiled loop now: a run of no steps."""
    global _loaded
    empty = np.zeros((0, 8), dtype=np.int64)
    _steps(0, 0, 0.0, 1.0, 0, 0.0, empty, np.zeros(1, np.uint32), np.zeros(1, np.int64), np.zeros(1),
           np.zeros(1, np.int32), np.zeros(1), np.zeros((0, 0)), np.zeros((1, 0)), np.zeros(0, np.intp), False,
           np.zeros(1, np.int64))
    _counter()
    _loaded = True

if AVAILABLE:
    import numba
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic

    @intrinsic
    def _call_step(typingctx, address, component, t, h):
        """fmi2DoStep(component, t, h, fmi2True) at ``address``."""
        sig = types.int32(types.int64, types.int64, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            i64, i32 = ir.IntType(64), ir.IntType(32)
            fnty = ir.FunctionType(i32, [i64, ir.DoubleType(), ir.DoubleType(), i32])
            function = builder.inttoptr(args[0], fnty.as_pointer())
            return builder.call(function, [args[1], args[2], args[3], ir.Constant(i32, 1)])
        return sig, codegen

    @intrinsic
    def _call_values(typingctx, address, component, vr, n, buffer):
        """fmi2Get*/fmi2Set*(component, vr, n, buffer) at ``address``."""
        sig = types.int32(types.int64, types.int64, types.int64, types.int64, types.int64)

        def codegen(context, builder, signature, args):
            i64 = ir.IntType(64)
            fnty = ir.FunctionType(ir.IntType(32), [i64, i64, i64, i64])
            function = builder.inttoptr(args[0], fnty.as_pointer())
            return builder.call(function, list(args[1:]))
        return sig, codegen

    @intrinsic
    def _cycles(typingctx):
        """The processor's cycle counter (0 where there is none): the timing of the calls."""
        sig = types.int64()

        def codegen(context, builder, signature, args):
            fnty = ir.FunctionType(ir.IntType(64), [])
            counter = builder.module.declare_intrinsic("llvm.readcyclecounter", fnty=fnty)
            return builder.call(counter, [])
        return sig, codegen

    @numba.njit(cache=True, nogil=False)
    def _steps(first, end, t0, step, n_full, last, program, vr, index, reals, integers, values, external, table,
               columns, timed, cycles):
        """Steps ``first`` .. ``end - 1``; returns (the failed step or -1, its operation, its status)."""
        vr_base, real_base, integer_base = vr.ctypes.data, reals.ctypes.data, integers.ctypes.data
        for n in range(first, end):
            t = t0 + n * step
            h = step if n < n_full else last
            for k in range(program.shape[0]):
                op, function, component, vo, count, bo, io, c = program[k]
                if op == EXTERNAL:
                    reals[bo] = external[n - first, io]
                elif op == EXTERNAL_INTEGER:
                    integers[bo] = np.int32(external[n - first, io])
                elif op == SET_REAL:
                    for j in range(count):
                        reals[bo + j] = values[index[io + j]]
                elif op == SET_INTEGER:
                    for j in range(count):
                        integers[bo + j] = np.int32(values[index[io + j]])
                start = _cycles() if timed else 0
                if op == DO_STEP:
                    status = _call_step(function, component, t, h)
                elif op == GET_INTEGER or op == SET_INTEGER or op == EXTERNAL_INTEGER:
                    status = _call_values(function, component, vr_base + 4 * vo, count, integer_base + 4 * bo)
                else:
                    status = _call_values(function, component, vr_base + 4 * vo, count, real_base + 8 * bo)
                if timed:
                    cycles[c] += _cycles() - start
                if status > 1:
                    return n, k, status
                if op == GET_REAL:
                    for j in range(count):
                        values[index[io + j]] = reals[bo + j]
                elif op == GET_INTEGER:
                    for j in range(count):
                        values[index[io + j]] = integers[bo + j]
            for j in range(columns.shape[0]):
                table[n + 1, j] = values[columns[j]]
        return -1, -1, 0

    @numba.njit(cache=True)
    def _counter():
        return _cycles()


class Program:
    """The per-step operations of the master's plans, with the buffers they move values through."""

    def __init__(self, plans, order, stateful, algorithm, external):
        self.instances = []
        self._rows, self._vr, self._index, self._reals, self._integers = [], [], [], 0, 0
        for j, (batch, _) in enumerate(external):
            self._add(EXTERNAL if batch.kind == "Real" else EXTERNAL_INTEGER, batch.fmu, batch, j)
        if algorithm == "gauss-seidel":
            for name in order:
                self._moves(SET_REAL, plans[name].input_moves)
                self._add(DO_STEP, plans[name].instance)
                self._moves(GET_REAL, plans[name].output_moves)
        else:
            for name in order:
                self._add(DO_STEP, plans[name].instance)
            for plan in stateful:
                self._moves(GET_REAL, plan.output_moves)
            for name in order:
                self._moves(SET_REAL, plans[name].input_moves)
                if plans[name].feedthrough:
                    self._moves(GET_REAL, plans[name].output_moves)
        self.program = np.array(self._rows, dtype=np.int64).reshape(-1, 8)
        self.vr = np.array(self._vr, dtype=np.uint32)
        self.index = np.array(self._index, dtype=np.int64)
        self.reals = np.zeros(max(self._reals, 1))
        self.integers = np.zeros(max(self._integers, 1), dtype=np.int32)

    def _moves(self, real_op, moves):
        for batch, index in moves:   # the integer operation follows the real one
            self._add(real_op + (batch.kind != "Real"), batch.fmu, batch, index)

    def _add(self, op, instance, batch=None, index=()):
        if instance not in self.instances:
            self.instances.append(instance)
        row = [op, instance.function_address(FUNCTION[op]), instance.component_address, 0, 0, 0, 0,
               self.instances.index(instance)]
        if batch is not None:
            real = op in (EXTERNAL, GET_REAL, SET_REAL)
            row[3:7] = [len(self._vr), len(batch.infos), self._reals if real else self._integers,
                        index if op in (EXTERNAL, EXTERNAL_INTEGER) else len(self._index)]
            self._vr.extend(i.value_reference for i in batch.infos)
            if op not in (EXTERNAL, EXTERNAL_INTEGER):
                self._index.extend(int(i) for i in index)
            if real:
                self._reals += len(batch.infos)
            else:
                self._integers += len(batch.infos)
        self._rows.append(row)

    def failed_call(self, k: int) -> tuple:
        """(instance, FMI function name without 'fmi2') of operation ``k``."""
        return self.instances[int(self.program[k, 7])], FUNCTION[int(self.program[k, 0])][4:]


def run(program: Program, values, table, columns, t0, step, n_full, last, n_rows, bar, interrupt, external,
        timed: bool) -> dict:
    """Step the program from row 0 to the last row of ``table``; returns the seconds spent in each
    instance's calls when ``timed`` (by the cycle counter, scaled by the chunks' wall time)."""
    warm_up()
    cycles = np.zeros(len(program.instances), dtype=np.int64)
    functions = [function for _, function in external]
    n, chunk, wall, counted = 0, 16, 0.0, 0
    while n < n_rows - 1:
        if interrupt.pending:
            raise KeyboardInterrupt
        end = min(n_rows - 1, n + chunk)
        profile = np.array([[f(t0 + k * step) for f in functions] for k in range(n, end)], dtype=float)
        profile = profile.reshape(end - n, len(functions))
        start, first_count = time.perf_counter(), _counter() if timed else 0
        failed, k, status = _steps(n, end, t0, step, n_full, last, program.program, program.vr, program.index,
                                   program.reals, program.integers, values, profile, table, columns, timed, cycles)
        elapsed = time.perf_counter() - start
        if timed:
            wall, counted = wall + elapsed, counted + _counter() - first_count
        if failed >= 0:
            instance, what = program.failed_call(k)
            instance._failed(what, status)
        n = end
        bar.update(n, t0 + (n - 1) * step + (step if n - 1 < n_full else last))
        chunk = int(min(max(chunk * CHUNK_SECONDS / max(elapsed, 1e-6), 1), 4 * chunk, 100_000))
    if not timed or counted <= 0:
        return {}
    return {inst.name: float(c) * wall / counted for inst, c in zip(program.instances, cycles)}
