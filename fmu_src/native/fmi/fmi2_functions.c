/* The FMI 2.0 co-simulation API over the shared instance (instance.c):
 * argument checks and type translation only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "instance.h"

typedef struct {
    fmi2CallbackFunctions callbacks;
} Host;

static void log_to_host(Instance *inst, int status, const char *category, const char *message) {
    Host *host = (Host *)inst->host;
    if (host && host->callbacks.logger)   /* the logger takes a printf format: pass the message as an argument */
        host->callbacks.logger(host->callbacks.componentEnvironment, inst->name, (fmi2Status)status, category,
                               "%s", message);
}

#define INSTANCE(c, function)                                                                 \
    Instance *inst = (Instance *)(c);                                                         \
    if (!inst) return fmi2Error;                                                              \
    (void)#function

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    INSTANCE(c, SetDebugLogging);
    (void)nCategories; (void)categories;
    inst->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)fmuResourceLocation; (void)visible;
    if (!functions || !functions->logger) return NULL;      /* nothing to tell the host with */
    const char *name = instanceName ? instanceName : "";
    Host *host = (Host *)calloc(1, sizeof(Host));
    if (!host) return NULL;
    host->callbacks = *functions;
    Instance *inst = instance_new(name, 2, log_to_host, host, loggingOn);
    if (!inst) { free(host); return NULL; }
    const char *problem = NULL;
    if (fmuType != fmi2CoSimulation) problem = "this FMU supports co-simulation only";
    else if (!fmuGUID || strcmp(fmuGUID, INSTANTIATION_TOKEN) != 0)
        problem = "the GUID does not match this FMU's modelDescription.xml (" INSTANTIATION_TOKEN ")";
    else if (!instanceName || !instanceName[0]) problem = "the instance name is empty";
    if (problem) {
        report(inst, "fmi2Instantiate refused: %s", problem);
        instance_free(inst);
        free(host);
        return NULL;
    }
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = (Instance *)c;
    if (!inst) return;
    free(inst->host);
    instance_free(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE(c, SetupExperiment);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    return (fmi2Status)instance_setup_experiment(inst, startTime);
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    INSTANCE(c, EnterInitializationMode);
    return (fmi2Status)instance_enter_initialization(inst);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    INSTANCE(c, ExitInitializationMode);
    return (fmi2Status)instance_exit_initialization(inst);
}

fmi2Status fmi2Terminate(fmi2Component c) {
    INSTANCE(c, Terminate);
    return (fmi2Status)instance_terminate(inst);
}

fmi2Status fmi2Reset(fmi2Component c) {
    INSTANCE(c, Reset);
    instance_reset(inst);
    return fmi2OK;
}

/* -- values -------------------------------------------------------------------------- */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    INSTANCE(c, GetReal);
    if (instance_check_references(inst, vr, nvr, 0, "Real") != STATUS_OK) return fmi2Error;
    return (fmi2Status)instance_get(inst, vr, nvr, value);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    INSTANCE(c, GetInteger);
    if (instance_check_references(inst, vr, nvr, 1, "Integer") != STATUS_OK) return fmi2Error;
    if (nvr > 0 && !value) return (fmi2Status)report(inst, "the value buffer is NULL");
    for (size_t i = 0; i < nvr; i++) value[i] = (fmi2Integer)VALUE(inst, vr[i]);
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    INSTANCE(c, SetReal);
    if (instance_check_references(inst, vr, nvr, 0, "Real") != STATUS_OK) return fmi2Error;
    return (fmi2Status)instance_set(inst, vr, nvr, value);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    INSTANCE(c, SetInteger);
    if (instance_check_references(inst, vr, nvr, 1, "Integer") != STATUS_OK) return fmi2Error;
    if (nvr > 0 && !value) return (fmi2Status)report(inst, "the values are NULL");
    double *values = (double *)malloc((nvr ? nvr : 1) * sizeof(double));
    if (!values) return (fmi2Status)report(inst, "fmi2SetInteger failed: out of memory");
    for (size_t i = 0; i < nvr; i++) values[i] = value[i];
    fmi2Status status = (fmi2Status)instance_set(inst, vr, nvr, values);
    free(values);
    return status;
}

/* there are no Boolean or String variables: any reference is refused */
static fmi2Status no_such_variables(Instance *inst, const fmi2ValueReference vr[], size_t nvr, const char *type) {
    if (nvr == 0) return fmi2OK;
    if (!vr) return (fmi2Status)report(inst, "the value references are NULL");
    if (!instance_is_variable(vr[0]))
        return (fmi2Status)report(inst, "value reference %u is not a variable of %s", vr[0], MODEL_NAME);
    return (fmi2Status)report(inst, "value reference %u (%s, a %s) is not a variable of type %s", vr[0],
                              VARIABLES[vr[0]].name, type_name(inst, vr[0]), type);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    INSTANCE(c, GetBoolean);
    (void)value;
    return no_such_variables(inst, vr, nvr, "Boolean");
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    INSTANCE(c, GetString);
    (void)value;
    return no_such_variables(inst, vr, nvr, "String");
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    INSTANCE(c, SetBoolean);
    (void)value;
    return no_such_variables(inst, vr, nvr, "Boolean");
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    INSTANCE(c, SetString);
    (void)value;
    return no_such_variables(inst, vr, nvr, "String");
}

/* -- FMU states -------------------------------------------------------------------------- */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    INSTANCE(c, GetFMUstate);
    if (!FMUstate) return (fmi2Status)report(inst, "getFMUstate refused: the state pointer is NULL");
    InstanceData *state = *FMUstate ? (InstanceData *)*FMUstate : instance_get_state(inst);
    if (!state) return fmi2Error;
    *state = inst->d;           /* a state given back is overwritten, as the standard allows */
    *FMUstate = state;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    INSTANCE(c, SetFMUstate);
    return (fmi2Status)instance_set_state(inst, (const InstanceData *)FMUstate);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    INSTANCE(c, FreeFMUstate);
    if (FMUstate) { free(*FMUstate); *FMUstate = NULL; }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    INSTANCE(c, SerializedFMUstateSize);
    if (!FMUstate || !size) return (fmi2Status)report(inst, "serializedFMUstateSize refused: a NULL argument");
    *size = instance_serialized_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    INSTANCE(c, SerializeFMUstate);
    if (!FMUstate || !serializedState) return (fmi2Status)report(inst, "serializeFMUstate refused: a NULL argument");
    if (size < instance_serialized_size())
        return (fmi2Status)report(inst, "serializeFMUstate refused: the buffer of %lu bytes is smaller than %lu",
                                  (unsigned long)size, (unsigned long)instance_serialized_size());
    instance_serialize((const InstanceData *)FMUstate, (unsigned char *)serializedState);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    INSTANCE(c, DeSerializeFMUstate);
    if (!FMUstate) return (fmi2Status)report(inst, "deSerializeFMUstate refused: the state pointer is NULL");
    /* as fmi2GetFMUstate: NULL asks for a new state, anything else is one this FMU returned, reused */
    return (fmi2Status)instance_deserialize(inst, (const unsigned char *)serializedState, size,
                                            (InstanceData **)FMUstate);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    INSTANCE(c, GetDirectionalDerivative);
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    return (fmi2Status)report(inst, "directional derivatives are not provided by this FMU");
}

/* -- co-simulation ------------------------------------------------------------------------ */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    INSTANCE(c, SetRealInputDerivatives);
    (void)vr; (void)nvr; (void)order; (void)value;
    return (fmi2Status)report(inst, "input derivatives are not supported (canInterpolateInputs = false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    INSTANCE(c, GetRealOutputDerivatives);
    (void)vr; (void)nvr; (void)order; (void)value;
    return (fmi2Status)report(inst, "output derivatives are not provided (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    INSTANCE(c, DoStep);
    (void)noSetFMUStatePriorToCurrentPoint;
    return (fmi2Status)instance_do_step(inst, currentCommunicationPoint, communicationStepSize);
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    INSTANCE(c, CancelStep);
    return (fmi2Status)report(inst, "cancelStep refused: doStep never runs asynchronously");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    INSTANCE(c, GetStatus);
    (void)s; (void)value;
    return (fmi2Status)report(inst, "getStatus refused: doStep never runs asynchronously");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    INSTANCE(c, GetRealStatus);
    if (s == fmi2LastSuccessfulTime && value) { *value = instance_time(inst); return fmi2OK; }
    return (fmi2Status)report(inst, "getRealStatus: only fmi2LastSuccessfulTime is provided");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    INSTANCE(c, GetIntegerStatus);
    (void)s; (void)value;
    return (fmi2Status)report(inst, "getIntegerStatus refused: no integer status is provided");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    INSTANCE(c, GetBooleanStatus);
    if (s == fmi2Terminated && value) { *value = inst->d.faulted ? fmi2True : fmi2False; return fmi2OK; }
    return (fmi2Status)report(inst, "getBooleanStatus: only fmi2Terminated is provided");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    INSTANCE(c, GetStringStatus);
    (void)s; (void)value;
    return (fmi2Status)report(inst, "getStringStatus refused: no string status is provided");
}
