"""Run in a process of its own by test_interop: the SSP system and each FMU
in libcosim (the Open Simulation Platform's co-simulation library), results
as JSON on stdout.  libcosim's times and steps are integer nanoseconds."""
import json
import sys
from pathlib import Path

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NS = 1_000_000_000


def references(execution, index):
    return {v.name.decode(): v.reference for v in execution.slave_variables(index)}


def series(execution, component, variable, stop_ns, step_ns, start_values=None):
    for (comp, var), value in (start_values or {}).items():
        i = execution.slave_index_from_instance_name(comp)
        execution.real_initial_value(i, references(execution, i)[var], value)
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    index = execution.slave_index_from_instance_name(component)
    observer.start_time_series(index, references(execution, index)[variable], CosimVariableType.REAL)
    assert execution.simulate_until(target_time=stop_ns)
    n = stop_ns // step_ns
    times, _, values = observer.time_series_real_samples(index, references(execution, index)[variable],
                                                         from_step=0, sample_count=n + 1)
    return [t / NS for t in times], list(values)


def main():
    ssp, fmu_dir, step_ns = sys.argv[1], sys.argv[2], int(sys.argv[3])
    log_output_level(CosimLogLevel.ERROR)
    out = {}
    ex = CosimExecution.from_ssp_file(ssp_path=ssp, step_size=step_ns)
    out["system_default"] = series(ex, "RotorBearing", "x", 50_000_000, step_ns)
    # a run-up after the start transient (see test_interop.RUN_UP), at the step and half of it,
    # and with an unbalance 10 % too large
    runup = {("MotorLoad", "speed_start_rpm"): 3000.0, ("MotorLoad", "speed_end_rpm"): 6000.0,
             ("MotorLoad", "ramp_start"): 0.15, ("MotorLoad", "ramp_time"): 0.1, ("Unbalance", "unbalance"): 2e-6}
    for key, step, unbalance in (("system_runup", step_ns, 2e-6), ("system_runup_half_step", step_ns // 2, 2e-6),
                                 ("system_runup_wrong_unbalance", step_ns, 2.2e-6)):
        ex = CosimExecution.from_ssp_file(ssp_path=ssp, step_size=step)
        out[key] = series(ex, "RotorBearing", "x", 300_000_000, step,
                          {**runup, ("Unbalance", "unbalance"): unbalance})
    for name, variable in (("RotorBearing", "x"), ("MotorLoad", "omega"), ("Unbalance", "F_rot")):
        ex = CosimExecution.from_step_size(step_size=step_ns)
        ex.add_local_slave(CosimLocalSlave(fmu_path=f"{fmu_dir}/{name}.fmu", instance_name=name))
        start = {("Unbalance", "unbalance"): 1e-6} if name == "Unbalance" else None
        out[f"alone_{name}"] = series(ex, name, variable, 20_000_000, step_ns, start)
    # the system FMUs at a system tool's step of 10 ms: an interval output, over the whole step
    for name in ("EVCompressor", "EVCompressor2B"):
        if not Path(f"{fmu_dir}/native/{name}.fmu").is_file():    # a folder of native FMUs only
            continue
        ex = CosimExecution.from_step_size(step_size=10_000_000)
        ex.add_local_slave(CosimLocalSlave(fmu_path=f"{fmu_dir}/native/{name}.fmu", instance_name=name))
        variable = "x_p2p" if name == "EVCompressor" else "bearing_a.x_p2p"
        out[f"system_fmu_{name}"] = series(ex, name, variable, 200_000_000, 10_000_000)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
