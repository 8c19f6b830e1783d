/* FMI 3.0 (Model Exchange and Co-Simulation): thin wrappers over the version-neutral glue
 * of model.h. Importers look up every function of fmi3Functions.h, so all are exported;
 * those this FMU does not support log why and return fmi3Error. Value reference 0 is the
 * independent variable `time`. */
#include "fmi3Functions.h"

#include "model.h"

#define INSTANCE ((ModelInstance *)instance)
#define VR_TIME 0

static void logAdapter(const ModelInstance *comp, Status status, const char *category,
                       const char *message) {
    ((fmi3LogMessageCallback)comp->logger)(comp->environment, (fmi3Status)status, category,
                                           message);
}

static Status getTimeOrFloat64(ModelInstance *comp, const char *function,
                               fmi3ValueReference vr, double *value) {
    if (vr != VR_TIME) return getFloat64(comp, function, vr, value);
    *value = comp->time;
    return OK;
}

/* The per-value loops of the getters and setters, after the state, NULL and count checks. */
#define CHECK_VALUE_ARRAYS(states)                                                        \
    if (!allowedIn(INSTANCE, __func__, NULL, states) ||                                   \
        !validArray(INSTANCE, __func__, "valueReferences", valueReferences,               \
                    nValueReferences) ||                                                  \
        !validArray(INSTANCE, __func__, "values", values, nValues) ||                     \
        !validCount(INSTANCE, __func__, "nValues", nValues, nValueReferences))            \
    return fmi3Error

#define GET_VALUES(getter, type)                                                          \
    CHECK_VALUE_ARRAYS(READABLE);                                                         \
    for (size_t i = 0; i < nValueReferences; i++) {                                       \
        type v;                                                                           \
        if (getter(INSTANCE, __func__, valueReferences[i], &v) != OK) return fmi3Error;   \
        values[i] = v;                                                                    \
    }                                                                                     \
    return fmi3OK

#define SET_VALUES(setter)                                                                \
    CHECK_VALUE_ARRAYS(READABLE);                                                         \
    for (size_t i = 0; i < nValueReferences; i++)                                         \
        if (setter(INSTANCE, __func__, valueReferences[i], values[i]) != OK)              \
            return fmi3Error;                                                             \
    return fmi3OK

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn,
                               size_t nCategories, const fmi3String categories[]) {
    if (!instance || !validArray(INSTANCE, __func__, "categories", categories, nCategories))
        return fmi3Error;
    INSTANCE->loggingOn = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
                                          fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logger) {
    (void)resourcePath;
    (void)visible;
    return createInstance(__func__, instanceName, ModelExchange, instantiationToken,
                          "instantiation token", loggingOn, logAdapter, (GenericFunction)logger,
                          instanceEnvironment);
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logger, fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    ModelInstance *comp = createInstance(__func__, instanceName, CoSimulation,
                                         instantiationToken, "instantiation token", loggingOn,
                                         logAdapter, (GenericFunction)logger,
                                         instanceEnvironment);
    if (comp && eventModeUsed) {
        logError(comp, "%s: eventModeUsed = true: this FMU has no event mode in "
                 "Co-Simulation (hasEventMode = false)", __func__);
        freeInstance(comp);
        return NULL;
    }
    return comp;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logger, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    if (logger)
        logger(instanceEnvironment, fmi3Error, "logStatusError",
                   "fmi3InstantiateScheduledExecution: not supported by this FMU");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) { freeInstance(INSTANCE); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    return (fmi3Status)enterInitializationMode(INSTANCE, __func__, startTime);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    return (fmi3Status)exitInitializationMode(INSTANCE, __func__);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode)) return fmi3Error;
    INSTANCE->state = EventMode;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode | StepMode))
        return fmi3Error;
    INSTANCE->state = Terminated;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    if (!instance) return fmi3Error;
    resetInstance(INSTANCE);
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    GET_VALUES(getTimeOrFloat64, double);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Int32 values[], size_t nValues) {
    GET_VALUES(getInt32, int32_t);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[],
                          size_t nValues) {
    SET_VALUES(setFloat64);
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Int32 values[], size_t nValues) {
    SET_VALUES(setInt32);
}

/* Getters and setters of the types the glue has no variables of. */
#define NO_VARIABLES(name, type, ctype, constness)                                        \
    fmi3Status name(fmi3Instance instance, const fmi3ValueReference valueReferences[],    \
                    size_t nValueReferences, constness ctype values[], size_t nValues) {  \
        (void)valueReferences;                                                            \
        (void)values;                                                                     \
        (void)nValues;                                                                    \
        return instance ? (fmi3Status)noVariablesOfType(INSTANCE, #name, type,            \
                                                        nValueReferences)                 \
                        : fmi3Error;                                                      \
    }
#define GETTER_AND_SETTER(type, ctype)                                                    \
    NO_VARIABLES(fmi3Get##type, #type, ctype, )                                           \
    NO_VARIABLES(fmi3Set##type, #type, ctype, const)

GETTER_AND_SETTER(Float32, fmi3Float32)
GETTER_AND_SETTER(Int8, fmi3Int8)
GETTER_AND_SETTER(UInt8, fmi3UInt8)
GETTER_AND_SETTER(Int16, fmi3Int16)
GETTER_AND_SETTER(UInt16, fmi3UInt16)
GETTER_AND_SETTER(UInt32, fmi3UInt32)
GETTER_AND_SETTER(Int64, fmi3Int64)
GETTER_AND_SETTER(UInt64, fmi3UInt64)
GETTER_AND_SETTER(Boolean, fmi3Boolean)
GETTER_AND_SETTER(String, fmi3String)

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    return allowedIn(INSTANCE, __func__, NULL, EventMode | StepMode) ? fmi3OK : fmi3Error;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance,
                                    fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode)) return fmi3Error;
    fmi3Boolean *flags[] = {discreteStatesNeedUpdate, terminateSimulation,
                            nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged,
                            nextEventTimeDefined};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
        if (flags[i]) *flags[i] = fmi3False;
    if (nextEventTime) *nextEventTime = 0.0;
    return fmi3OK;
}

/* ---- Model Exchange ------------------------------------------------------------------- */

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode)) return fmi3Error;
    INSTANCE->state = ContinuousTimeMode;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowedIn(INSTANCE, __func__, NULL, ContinuousTimeMode) ||
        !validArray(INSTANCE, __func__, "enterEventMode", enterEventMode, 1) ||
        !validArray(INSTANCE, __func__, "terminateSimulation", terminateSimulation, 1))
        return fmi3Error;
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode)) return fmi3Error;
    INSTANCE->time = time;
    INSTANCE->isDirtyValues = true;
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode | ContinuousTimeMode) ||
        !validCount(INSTANCE, __func__, "nContinuousStates", nContinuousStates, N_STATES) ||
        !validArray(INSTANCE, __func__, "continuousStates", continuousStates,
                    nContinuousStates))
        return fmi3Error;
    return (fmi3Status)setContinuousStates(INSTANCE, __func__, continuousStates);
}

#define GET_STATE_VECTOR(getter, x)                                                       \
    if (!allowedIn(INSTANCE, __func__, NULL,                                              \
                   InitializationMode | EventMode | ContinuousTimeMode | Terminated) ||   \
        !validCount(INSTANCE, __func__, "nContinuousStates", nContinuousStates,           \
                    N_STATES) ||                                                          \
        !validArray(INSTANCE, __func__, #x, x, nContinuousStates))                        \
        return fmi3Error;                                                                 \
    getter(INSTANCE, x);                                                                  \
    return fmi3OK

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    GET_STATE_VECTOR(getDerivatives, derivatives);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    GET_STATE_VECTOR(getContinuousStates, continuousStates);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators) {
    (void)eventIndicators;
    if (!instance || !validCount(INSTANCE, __func__, "nEventIndicators", nEventIndicators, 0))
        return fmi3Error;
    return fmi3OK;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    if (!instance ||
        !validCount(INSTANCE, __func__, "nContinuousStates", nContinuousStates, N_STATES) ||
        !validArray(INSTANCE, __func__, "nominals", nominals, nContinuousStates))
        return fmi3Error;
    for (size_t i = 0; i < nContinuousStates; i++) nominals[i] = 1.0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    if (!instance || !validArray(INSTANCE, __func__, "nEventIndicators", nEventIndicators, 1))
        return fmi3Error;
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    if (!instance ||
        !validArray(INSTANCE, __func__, "nContinuousStates", nContinuousStates, 1))
        return fmi3Error;
    *nContinuousStates = N_STATES;
    return fmi3OK;
}

/* ---- Co-Simulation -------------------------------------------------------------------- */

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    if (!allowedIn(INSTANCE, __func__, NULL, EventMode)) return fmi3Error;
    if (INSTANCE->type != CoSimulation) return (fmi3Status)unsupported(INSTANCE, __func__);
    INSTANCE->state = StepMode;
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!instance) return fmi3Error;
    Status status = doStep(INSTANCE, __func__, currentCommunicationPoint,
                           communicationStepSize);
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = INSTANCE->time;
    return (fmi3Status)status;
}

/* The functions this FMU does not support are in fmi3Unsupported.c. */
