/* FMI 2.0 (Model Exchange and Co-Simulation): thin wrappers over the version-neutral glue
 * of model.h. Every function of fmi2Functions.h is exported; those this FMU does not
 * support log why and return fmi2Error. */
#include "fmi2Functions.h"

#include "model.h"

#define INSTANCE ((ModelInstance *)c)

/* Unknown categories in fmi2SetDebugLogging are accepted; every error is always logged. */
static void logAdapter(const ModelInstance *comp, Status status, const char *category,
                       const char *message) {
    /* the message goes as the format string: the glue's messages contain no '%' */
    ((fmi2CallbackLogger)comp->logger)(comp->environment, comp->instanceName,
                                       (fmi2Status)status, category, message);
}

/* The per-value loops of the getters and setters, after the state check and NULL checks. */
#define GET_VALUES(states, getter, type)                                                  \
    if (!allowedIn(INSTANCE, __func__, NULL, states) ||                                   \
        !validArray(INSTANCE, __func__, "vr", vr, nvr) ||                                 \
        !validArray(INSTANCE, __func__, "value", value, nvr))                             \
        return fmi2Error;                                                                 \
    for (size_t i = 0; i < nvr; i++) {                                                    \
        type v;                                                                           \
        if (getter(INSTANCE, __func__, vr[i], &v) != OK) return fmi2Error;                \
        value[i] = v;                                                                     \
    }                                                                                     \
    return fmi2OK

#define SET_VALUES(setter, type)                                                          \
    if (!c || !validArray(INSTANCE, __func__, "vr", vr, nvr) ||                           \
        !validArray(INSTANCE, __func__, "value", value, nvr))                             \
        return fmi2Error;                                                                 \
    for (size_t i = 0; i < nvr; i++)                                                      \
        if (setter(INSTANCE, __func__, vr[i], (type)value[i]) != OK) return fmi2Error;    \
    return fmi2OK

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    if (!c || !validArray(INSTANCE, __func__, "categories", categories, nCategories))
        return fmi2Error;
    INSTANCE->loggingOn = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    if (!functions) return NULL;
    return createInstance(__func__, instanceName,
                          fmuType == fmi2ModelExchange ? ModelExchange : CoSimulation, fmuGUID,
                          "GUID", loggingOn, logAdapter, (GenericFunction)functions->logger,
                          functions->componentEnvironment);
}

void fmi2FreeInstance(fmi2Component c) { freeInstance(INSTANCE); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (!allowedIn(INSTANCE, __func__, NULL, Instantiated)) return fmi2Error;
    INSTANCE->startTime = INSTANCE->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    if (!c) return fmi2Error;
    return (fmi2Status)enterInitializationMode(INSTANCE, __func__, INSTANCE->startTime);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return (fmi2Status)exitInitializationMode(INSTANCE, __func__);
}

fmi2Status fmi2Terminate(fmi2Component c) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode | StepMode))
        return fmi2Error;
    INSTANCE->state = Terminated;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    if (!c) return fmi2Error;
    resetInstance(INSTANCE);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    GET_VALUES(READABLE, getFloat64, double);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    GET_VALUES(READABLE, getInt32, int32_t);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    SET_VALUES(setFloat64, double);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    SET_VALUES(setInt32, int32_t);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    (void)vr;
    (void)value;
    return c ? (fmi2Status)noVariablesOfType(INSTANCE, __func__, "Boolean", nvr) : fmi2Error;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    (void)vr;
    (void)value;
    return c ? (fmi2Status)noVariablesOfType(INSTANCE, __func__, "String", nvr) : fmi2Error;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    (void)vr;
    (void)value;
    return c ? (fmi2Status)noVariablesOfType(INSTANCE, __func__, "Boolean", nvr) : fmi2Error;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    (void)vr;
    (void)value;
    return c ? (fmi2Status)noVariablesOfType(INSTANCE, __func__, "String", nvr) : fmi2Error;
}

/* ---- Model Exchange ------------------------------------------------------------------- */

fmi2Status fmi2EnterEventMode(fmi2Component c) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode)) return fmi2Error;
    INSTANCE->state = EventMode;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode) ||
        !validArray(INSTANCE, __func__, "eventInfo", eventInfo, 1))
        return fmi2Error;
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode)) return fmi2Error;
    INSTANCE->state = ContinuousTimeMode;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowedIn(INSTANCE, __func__, NULL, ContinuousTimeMode) ||
        !validArray(INSTANCE, __func__, "enterEventMode", enterEventMode, 1) ||
        !validArray(INSTANCE, __func__, "terminateSimulation", terminateSimulation, 1))
        return fmi2Error;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode)) return fmi2Error;
    INSTANCE->time = time;
    INSTANCE->isDirtyValues = true;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode) ||
        !validCount(INSTANCE, __func__, "nx", nx, N_STATES) ||
        !validArray(INSTANCE, __func__, "x", x, nx))
        return fmi2Error;
    return (fmi2Status)setContinuousStates(INSTANCE, __func__, x);
}

/* The state vector and its derivative, for fmi2GetContinuousStates and fmi2GetDerivatives. */
#define GET_STATE_VECTOR(getter)                                                          \
    if (!allowedIn(INSTANCE, __func__, NULL,                                              \
                   InitializationMode | EventMode | ContinuousTimeMode | Terminated) ||   \
        !validCount(INSTANCE, __func__, "nx", nx, N_STATES) ||                            \
        !validArray(INSTANCE, __func__, "x", x, nx))                                      \
        return fmi2Error;                                                                 \
    getter(INSTANCE, x);                                                                  \
    return fmi2OK

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real x[], size_t nx) {
    GET_STATE_VECTOR(getDerivatives);
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    GET_STATE_VECTOR(getContinuousStates);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators;
    if (!c || !validCount(INSTANCE, __func__, "ni", ni, 0)) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[],
                                             size_t nx) {
    if (!c || !validCount(INSTANCE, __func__, "nx", nx, N_STATES) ||
        !validArray(INSTANCE, __func__, "x_nominal", x_nominal, nx))
        return fmi2Error;
    for (size_t i = 0; i < nx; i++) x_nominal[i] = 1.0;
    return fmi2OK;
}

/* ---- Co-Simulation -------------------------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    return (fmi2Status)doStep(INSTANCE, __func__, currentCommunicationPoint,
                              communicationStepSize);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    if (!allowedIn(INSTANCE, __func__, NULL, READABLE) ||
        !validArray(INSTANCE, __func__, "value", value, 1))
        return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return (fmi2Status)unsupported(INSTANCE, __func__);
    *value = INSTANCE->time;
    return fmi2OK;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    if (!allowedIn(INSTANCE, __func__, NULL, READABLE) ||
        !validArray(INSTANCE, __func__, "value", value, 1))
        return fmi2Error;
    if (s != fmi2Terminated) return (fmi2Status)unsupported(INSTANCE, __func__);
    *value = fmi2False;
    return fmi2OK;
}

/* ---- not supported: each logs and returns fmi2Error ------------------------------------ */

#define UNSUPPORTED return c ? (fmi2Status)unsupported(INSTANCE, __func__) : fmi2Error

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) { UNSUPPORTED; }

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) { UNSUPPORTED; }

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) { UNSUPPORTED; }

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    UNSUPPORTED;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size) {
    UNSUPPORTED;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate) {
    UNSUPPORTED;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    UNSUPPORTED;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    UNSUPPORTED;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    UNSUPPORTED;
}

fmi2Status fmi2CancelStep(fmi2Component c) { UNSUPPORTED; }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    UNSUPPORTED;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    UNSUPPORTED;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    UNSUPPORTED;
}

#pragma GCC diagnostic pop
