/* The FMI 3.0 co-simulation API over the shared instance (instance.c):
 * argument checks and type translation only.  Array outputs (RotorBearing's
 * ball_loads, sized by the structural parameter n_balls) come from the
 * model's model_array. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "instance.h"
#include "model.h"

typedef struct {
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log_message;
} Host;

static void log_to_host(Instance *inst, int status, const char *category, const char *message) {
    Host *host = (Host *)inst->host;
    if (host && host->log_message) host->log_message(host->environment, (fmi3Status)status, category, message);
}

#define INSTANCE(instance)                                                                    \
    Instance *inst = (Instance *)(instance);                                                  \
    if (!inst) return fmi3Error

static fmi3Status refuse(Instance *inst, const char *what) {
    return (fmi3Status)report(inst, "%s is not supported by this co-simulation FMU", what);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    INSTANCE(instance);
    (void)nCategories; (void)categories;
    inst->logging_on = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)intermediateUpdate;
    Host *host = (Host *)calloc(1, sizeof(Host));
    if (!host) return NULL;
    host->environment = instanceEnvironment;
    host->log_message = logMessage;
    Instance *inst = instance_new(instanceName ? instanceName : "", 3, log_to_host, host, loggingOn);
    if (!inst) { free(host); return NULL; }
    const char *problem = NULL;
    if (!instantiationToken || strcmp(instantiationToken, INSTANTIATION_TOKEN) != 0)
        problem = "the instantiationToken does not match this FMU's modelDescription.xml (" INSTANTIATION_TOKEN ")";
    else if (!instanceName || !instanceName[0]) problem = "the instance name is empty";
    else if (eventModeUsed) problem = "event mode is not supported (hasEventMode = false)";
    else if (nRequiredIntermediateVariables > 0) problem = "intermediate updates are not supported";
    if (problem) {
        report(inst, "fmi3InstantiateCoSimulation refused: %s", problem);
        instance_free(inst);
        free(host);
        return NULL;
    }
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               "this FMU supports co-simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               "this FMU supports co-simulation only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) {
    Instance *inst = (Instance *)instance;
    if (!inst) return;
    free(inst->host);
    instance_free(inst);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INSTANCE(instance);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    if (inst->d.phase == PHASE_CONFIGURATION)
        return (fmi3Status)report(inst, "enterInitializationMode refused: exit configuration mode first");
    int status = instance_setup_experiment(inst, startTime);
    if (status != STATUS_OK) return (fmi3Status)status;
    return (fmi3Status)instance_enter_initialization(inst);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    INSTANCE(instance);
    return (fmi3Status)instance_exit_initialization(inst);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    INSTANCE(instance);
    return refuse(inst, "event mode");
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    INSTANCE(instance);
    return (fmi3Status)instance_terminate(inst);
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    INSTANCE(instance);
    instance_reset(inst);
    return fmi3OK;
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    INSTANCE(instance);
    if (inst->d.phase != PHASE_INSTANTIATED)
        return (fmi3Status)report(inst, "enterConfigurationMode refused: only from the instantiated state "
                                  "(the structural parameters are fixed once initialized)");
    inst->d.phase = PHASE_CONFIGURATION;
    return fmi3OK;
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    INSTANCE(instance);
    if (inst->d.phase != PHASE_CONFIGURATION)
        return (fmi3Status)report(inst, "exitConfigurationMode refused: the FMU is not in configuration mode");
    inst->d.phase = PHASE_INSTANTIATED;
    return fmi3OK;
}

/* -- values ------------------------------------------------------------------------------ */
static int is_array(Instance *inst, fmi3ValueReference vr) { return model_array(inst, vr, NULL) >= 0; }

static fmi3Status check_kind(Instance *inst, const fmi3ValueReference vr[], size_t nvr, int kind, const char *name,
                             int allow_arrays) {
    if (nvr > 0 && !vr) return (fmi3Status)report(inst, "the value references are NULL");
    for (size_t i = 0; i < nvr; i++) {
        if (allow_arrays && (is_array(inst, vr[i]) || vr[i] == VR_time)) continue;
        if (vr[i] == VR_time)
            return (fmi3Status)report(inst, "value reference %u is the time and cannot be set", vr[i]);
        if (is_array(inst, vr[i]))
            return (fmi3Status)report(inst, "value reference %u is an output array and cannot be set", vr[i]);
        int status = instance_check_references(inst, &vr[i], 1, kind, name);
        if (status != STATUS_OK) return (fmi3Status)status;
    }
    return fmi3OK;
}

static fmi3Status wrong_count(Instance *inst, size_t expected, size_t given) {
    return (fmi3Status)report(inst, "nValues = %lu does not match the %lu values of the variables given",
                              (unsigned long)given, (unsigned long)expected);
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    INSTANCE(instance);
    fmi3Status status = check_kind(inst, vr, nvr, TYPE_FLOAT64, "Float64", 1);
    if (status != fmi3OK) return status;
    size_t needed = 0;
    for (size_t i = 0; i < nvr; i++) {
        long n = model_array(inst, vr[i], NULL);
        needed += n >= 0 ? (size_t)n : 1;
    }
    if (needed != nValues) return wrong_count(inst, needed, nValues);
    if (nValues > 0 && !values) return (fmi3Status)report(inst, "the value buffer is NULL");
    size_t k = 0;
    for (size_t i = 0; i < nvr; i++) {
        long n = model_array(inst, vr[i], values + k);
        if (n >= 0) k += (size_t)n;
        else values[k++] = vr[i] == VR_time ? instance_time(inst) : VALUE(inst, vr[i]);
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
    INSTANCE(instance);
    fmi3Status status = check_kind(inst, vr, nvr, TYPE_FLOAT64, "Float64", 0);
    if (status != fmi3OK) return status;
    if (nValues != nvr) return wrong_count(inst, nvr, nValues);
    return (fmi3Status)instance_set(inst, vr, nvr, values);
}

/* A value that a double cannot hold exactly is refused as the integer it is, before it becomes one:
 * an Int32 always fits; a UInt64 (n_balls, the structural parameter) above its maximum is refused. */
static fmi3Status int32_fits(Instance *inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[]) {
    (void)inst; (void)vr; (void)nvr; (void)values;
    return fmi3OK;
}

static fmi3Status uint64_fits(Instance *inst, const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 values[]) {
    for (size_t i = 0; i < nvr; i++) {
        const VariableInfo *v = &VARIABLES[vr[i]];
        if (v->checked && (double)values[i] > v->hi)     /* exact: hi is a small integer */
            return (fmi3Status)report(inst, "%s = %" PRIu64 " is not allowed: must be an integer in [%.0f, %.0f]",
                                      v->name, (uint64_t)values[i], v->lo, v->hi);
    }
    return fmi3OK;
}

#define INTEGER_ACCESS(Type, ctype, kind, fits)                                                                  \
    fmi3Status fmi3Get##Type(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, ctype values[],   \
                             size_t nValues) {                                                                  \
        INSTANCE(instance);                                                                                     \
        fmi3Status status = check_kind(inst, vr, nvr, kind, #Type, 0);                                          \
        if (status != fmi3OK) return status;                                                                    \
        if (nValues != nvr) return wrong_count(inst, nvr, nValues);                                             \
        if (nvr > 0 && !values) return (fmi3Status)report(inst, "the value buffer is NULL");                    \
        for (size_t i = 0; i < nvr; i++) values[i] = (ctype)VALUE(inst, vr[i]);                                 \
        return fmi3OK;                                                                                          \
    }                                                                                                           \
    fmi3Status fmi3Set##Type(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                  \
                             const ctype values[], size_t nValues) {                                            \
        INSTANCE(instance);                                                                                     \
        fmi3Status status = check_kind(inst, vr, nvr, kind, #Type, 0);                                          \
        if (status != fmi3OK) return status;                                                                    \
        if (nValues != nvr) return wrong_count(inst, nvr, nValues);                                             \
        if (nvr > 0 && !values) return (fmi3Status)report(inst, "the values are NULL");                         \
        status = fits(inst, vr, nvr, values);                                                                   \
        if (status != fmi3OK) return status;                                                                    \
        double *converted = (double *)malloc((nvr ? nvr : 1) * sizeof(double));                                 \
        if (!converted) return (fmi3Status)report(inst, "fmi3Set" #Type " failed: out of memory");              \
        for (size_t i = 0; i < nvr; i++) converted[i] = (double)values[i];                                      \
        status = (fmi3Status)instance_set(inst, vr, nvr, converted);                                            \
        free(converted);                                                                                        \
        return status;                                                                                          \
    }

INTEGER_ACCESS(Int32, fmi3Int32, TYPE_INT32, int32_fits)
INTEGER_ACCESS(UInt64, fmi3UInt64, TYPE_UINT64, uint64_fits)

/* there are no variables of the other types: any reference is refused */
static fmi3Status none_of_type(Instance *inst, const fmi3ValueReference vr[], size_t nvr, const char *type) {
    if (nvr == 0) return fmi3OK;
    if (!vr) return (fmi3Status)report(inst, "the value references are NULL");
    if (!instance_is_variable(vr[0]) && !is_array(inst, vr[0]) && vr[0] != VR_time)
        return (fmi3Status)report(inst, "value reference %u is not a variable of %s", vr[0], MODEL_NAME);
    return (fmi3Status)report(inst, "value reference %u is not a variable of type %s", vr[0], type);
}

#define NO_VARIABLES(Type, ctype)                                                                                \
    fmi3Status fmi3Get##Type(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, ctype values[],   \
                             size_t nValues) {                                                                  \
        INSTANCE(instance);                                                                                     \
        (void)values; (void)nValues;                                                                            \
        return none_of_type(inst, vr, nvr, #Type);                                                              \
    }                                                                                                           \
    fmi3Status fmi3Set##Type(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                  \
                             const ctype values[], size_t nValues) {                                            \
        INSTANCE(instance);                                                                                     \
        (void)values; (void)nValues;                                                                            \
        return none_of_type(inst, vr, nvr, #Type);                                                              \
    }

NO_VARIABLES(Float32, fmi3Float32)
NO_VARIABLES(Int8, fmi3Int8)
NO_VARIABLES(UInt8, fmi3UInt8)
NO_VARIABLES(Int16, fmi3Int16)
NO_VARIABLES(UInt16, fmi3UInt16)
NO_VARIABLES(UInt32, fmi3UInt32)
NO_VARIABLES(Int64, fmi3Int64)
NO_VARIABLES(Boolean, fmi3Boolean)
NO_VARIABLES(String, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    INSTANCE(instance);
    (void)valueSizes; (void)values; (void)nValues;
    return none_of_type(inst, vr, nvr, "Binary");
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    INSTANCE(instance);
    (void)valueSizes; (void)values; (void)nValues;
    return none_of_type(inst, vr, nvr, "Binary");
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    INSTANCE(instance);
    (void)values;
    return none_of_type(inst, vr, nvr, "Clock");
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    INSTANCE(instance);
    (void)values;
    return none_of_type(inst, vr, nvr, "Clock");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    INSTANCE(instance);
    (void)valueReference; (void)nDependencies;
    return refuse(inst, "fmi3GetNumberOfVariableDependencies (see the ModelStructure)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    INSTANCE(instance);
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    return refuse(inst, "fmi3GetVariableDependencies (see the ModelStructure)");
}

/* -- FMU states ------------------------------------------------------------------------------ */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    INSTANCE(instance);
    if (!FMUState) return (fmi3Status)report(inst, "getFMUState refused: the state pointer is NULL");
    InstanceData *state = *FMUState ? (InstanceData *)*FMUState : instance_get_state(inst);
    if (!state) return fmi3Error;
    *state = inst->d;
    *FMUState = state;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    INSTANCE(instance);
    return (fmi3Status)instance_set_state(inst, (const InstanceData *)FMUState);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    INSTANCE(instance);
    if (FMUState) { free(*FMUState); *FMUState = NULL; }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    INSTANCE(instance);
    if (!FMUState || !size) return (fmi3Status)report(inst, "serializedFMUStateSize refused: a NULL argument");
    *size = instance_serialized_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size) {
    INSTANCE(instance);
    if (!FMUState || !serializedState) return (fmi3Status)report(inst, "serializeFMUState refused: a NULL argument");
    if (size < instance_serialized_size())
        return (fmi3Status)report(inst, "serializeFMUState refused: the buffer of %lu bytes is smaller than %lu",
                                  (unsigned long)size, (unsigned long)instance_serialized_size());
    instance_serialize((const InstanceData *)FMUState, (unsigned char *)serializedState);
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    INSTANCE(instance);
    if (!FMUState) return (fmi3Status)report(inst, "deserializeFMUState refused: the state pointer is NULL");
    /* as fmi3GetFMUState: NULL asks for a new state, anything else is one this FMU returned, reused */
    return (fmi3Status)instance_deserialize(inst, (const unsigned char *)serializedState, size,
                                            (InstanceData **)FMUState);
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    INSTANCE(instance);
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return refuse(inst, "fmi3GetDirectionalDerivative");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    INSTANCE(instance);
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return refuse(inst, "fmi3GetAdjointDerivative");
}

/* -- clocks and model exchange: not provided -------------------------------------------------- */
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    return refuse(inst, "clocks");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    return refuse(inst, "clocks");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)shifts;
    return refuse(inst, "clocks");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(inst, "clocks");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)intervals;
    return refuse(inst, "clocks");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(inst, "clocks");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)shifts;
    return refuse(inst, "clocks");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(inst, "clocks");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    INSTANCE(instance);
    return refuse(inst, "fmi3EvaluateDiscreteStates");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    INSTANCE(instance);
    (void)discreteStatesNeedUpdate; (void)terminateSimulation; (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged; (void)nextEventTimeDefined; (void)nextEventTime;
    return refuse(inst, "fmi3UpdateDiscreteStates");
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    INSTANCE(instance);
    return refuse(inst, "model exchange");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    INSTANCE(instance);
    (void)noSetFMUStatePriorToCurrentPoint; (void)enterEventMode; (void)terminateSimulation;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    INSTANCE(instance);
    (void)time;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE(instance);
    (void)continuousStates; (void)nContinuousStates;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    INSTANCE(instance);
    (void)derivatives; (void)nContinuousStates;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    INSTANCE(instance);
    (void)eventIndicators; (void)nEventIndicators;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates) {
    INSTANCE(instance);
    (void)continuousStates; (void)nContinuousStates;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates) {
    INSTANCE(instance);
    (void)nominals; (void)nContinuousStates;
    return refuse(inst, "model exchange");
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    INSTANCE(instance);
    if (!nEventIndicators) return (fmi3Status)report(inst, "the result pointer is NULL");
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    INSTANCE(instance);
    if (!nContinuousStates) return (fmi3Status)report(inst, "the result pointer is NULL");
    *nContinuousStates = 0;
    return fmi3OK;
}

/* -- co-simulation ------------------------------------------------------------------------------ */
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    INSTANCE(instance);
    return refuse(inst, "event mode (and so fmi3EnterStepMode)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    INSTANCE(instance);
    (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues;
    return refuse(inst, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder = 0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    INSTANCE(instance);
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return (fmi3Status)report(inst, "doStep refused: an output argument is NULL");
    int status = instance_do_step(inst, currentCommunicationPoint, communicationStepSize);
    *eventHandlingNeeded = fmi3False;
    *earlyReturn = fmi3False;
    *terminateSimulation = inst->d.faulted ? fmi3True : fmi3False;
    *lastSuccessfulTime = instance_time(inst);
    return (fmi3Status)status;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    INSTANCE(instance);
    (void)clockReference; (void)activationTime;
    return refuse(inst, "scheduled execution");
}
