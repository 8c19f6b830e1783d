/* Version-neutral FMI glue: instance life cycle, logging, the one state check, and generic
 * access to the variables of MODEL_VARIABLES (modelDescription.h, generated from the model's
 * variables.toml) through their offsets in ModelData. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

#define VARIABLE_INFO(vr, field, name, type, causality, start, min, max, hasStart, positive) \
    {name, type, causality, offsetof(ModelData, field), start, min, max, hasStart, positive},

static const VariableInfo VARIABLES[N_VARIABLES] = {MODEL_VARIABLES(VARIABLE_INFO)};

/* Each variable's field must exist in ModelData and have the variable's C type. */
#define CHECK_FIELD(vr, field, name, type, ...)                                       \
    _Static_assert(_Generic(((ModelData *)0)->field, double: type == TypeFloat64,    \
                            int32_t: type == TypeInt32, default: 0),                 \
                   "ModelData." #field " must be double for Float64, int32_t for Int32");
MODEL_VARIABLES(CHECK_FIELD)

#define STATE_OFFSET(state, derivative) offsetof(ModelData, state),
#define DERIVATIVE_OFFSET(state, derivative) offsetof(ModelData, derivative),
static const size_t STATE_OFFSETS[N_STATES + 1] = {MODEL_STATES(STATE_OFFSET) 0};
static const size_t DERIVATIVE_OFFSETS[N_STATES + 1] = {MODEL_STATES(DERIVATIVE_OFFSET) 0};

static const char *const STATE_NAMES[] = {
    "StartAndEnd", "Instantiated", "InitializationMode", "EventMode", "ContinuousTimeMode",
    "StepMode", "Terminated"};
static const char *const TYPE_NAMES[] = {"Float64", "Int32"};

static void *fieldOf(ModelInstance *comp, size_t offset) {
    return (char *)&comp->modelData + offset;
}

void logMessage(const ModelInstance *comp, Status status, const char *category,
                const char *format, ...) {
    char message[1024];
    va_list args;
    if (!comp || !comp->logger || !comp->logAdapter) return;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    comp->logAdapter(comp, status, category, message);
}

static void setStartValues(ModelInstance *comp) {
    memset(&comp->modelData, 0, sizeof comp->modelData);
    for (size_t i = 0; i < N_VARIABLES; i++) {
        const VariableInfo *v = &VARIABLES[i];
        if (!v->hasStart) continue;
        if (v->type == TypeFloat64) *(double *)fieldOf(comp, v->offset) = v->start;
        else *(int32_t *)fieldOf(comp, v->offset) = (int32_t)v->start;
    }
    comp->isDirtyValues = true;
}

static bool supports(InterfaceType type) {
#if defined(MODEL_EXCHANGE) && defined(CO_SIMULATION)
    (void)type;
    return true;
#elif defined(MODEL_EXCHANGE)
    return type == ModelExchange;
#else
    return type == CoSimulation;
#endif
}

ModelInstance *createInstance(const char *function, const char *instanceName,
                              InterfaceType type, const char *token, const char *tokenName,
                              bool loggingOn,
                              LogAdapter *logAdapter, GenericFunction logger, void *environment) {
    ModelInstance *comp = calloc(1, sizeof *comp);
    if (!comp) return NULL;
    comp->instanceName = strdup(instanceName ? instanceName : "");
    comp->type = type;
    comp->loggingOn = loggingOn;
    comp->logAdapter = logAdapter;
    comp->logger = logger;
    comp->environment = environment;
    if (!comp->instanceName) {
        freeInstance(comp);
        return NULL;
    }
    if (!instanceName || !instanceName[0]) {
        logError(comp, "%s: the instance name is empty: expected a non-empty name", function);
    } else if (!supports(type)) {
        logError(comp, "%s: this FMU does not support %s", function,
                 type == ModelExchange ? "Model Exchange" : "Co-Simulation");
    } else if (!token || strcmp(token, INSTANTIATION_TOKEN) != 0) {
        logError(comp, "%s: %s %s does not match the FMU's %s", function, tokenName,
                 token ? token : "(null)", INSTANTIATION_TOKEN);
    } else {
        resetInstance(comp);
        return comp;
    }
    freeInstance(comp);
    return NULL;
}

void freeInstance(ModelInstance *comp) {
    if (!comp) return;
    free(comp->instanceName);
    free(comp);
}

void resetInstance(ModelInstance *comp) {
    comp->state = Instantiated;
    comp->startTime = comp->time = 0.0;
    comp->nSteps = 0;
    setStartValues(comp);
}

static void describeStates(int states, char *buffer, size_t size) {
    size_t used = 0;
    buffer[0] = '\0';
    for (int i = 0; i < (int)(sizeof STATE_NAMES / sizeof STATE_NAMES[0]); i++) {
        if (!(states & (1 << i)) || used >= size) continue;
        used += (size_t)snprintf(buffer + used, size - used, "%s%s", used ? ", " : "",
                                 STATE_NAMES[i]);
    }
}

static const char *stateName(ModelState state) {
    for (int i = 0; i < (int)(sizeof STATE_NAMES / sizeof STATE_NAMES[0]); i++)
        if ((int)state == (1 << i)) return STATE_NAMES[i];
    return "?";
}

/* The one state check: is `function` (on `variable`, if not NULL) allowed now? */
bool allowedIn(ModelInstance *comp, const char *function, const char *variable, int states) {
    char allowed[256];
    if (!comp) return false; /* no instance: no logger to report to */
    if (comp->state & states) return true;
    describeStates(states, allowed, sizeof allowed);
    logError(comp, "%s%s%s%s: not allowed in %s, only in %s", function,
             variable ? " (" : "", variable ? variable : "", variable ? ")" : "",
             stateName(comp->state), allowed);
    return false;
}

bool validArray(ModelInstance *comp, const char *function, const char *argument,
                const void *array, size_t n) {
    if (array || n == 0) return true;
    /* %lu, not %zu: the C runtime of MinGW's Windows DLLs (msvcrt) has no %zu */
    logError(comp, "%s: %s is NULL but %lu values were expected", function, argument,
             (unsigned long)n);
    return false;
}

bool validCount(ModelInstance *comp, const char *function, const char *argument,
                size_t n, size_t expected) {
    if (n == expected) return true;
    logError(comp, "%s: %s = %lu, expected %lu", function, argument, (unsigned long)n,
             (unsigned long)expected);
    return false;
}

Status enterInitializationMode(ModelInstance *comp, const char *function, double startTime) {
    if (!allowedIn(comp, function, NULL, Instantiated)) return Error;
    if (!isfinite(startTime)) {
        logError(comp, "%s: start time %g: expected a finite value", function, startTime);
        return Error;
    }
    comp->state = InitializationMode;
    comp->startTime = comp->time = startTime;
    comp->nSteps = 0;
    comp->isDirtyValues = true;
    return OK;
}

Status exitInitializationMode(ModelInstance *comp, const char *function) {
    if (!allowedIn(comp, function, NULL, InitializationMode)) return Error;
    comp->isDirtyValues = true;
    updateValues(comp); /* the initial state, from the final parameter values */
#ifdef CHECK_PARAMETERS
    char problem[512];
    if (!checkParameters(&comp->modelData, problem, sizeof problem)) {
        logError(comp, "%s: %s", function, problem);
        return Error;
    }
#endif
    comp->state = comp->type == CoSimulation ? StepMode : EventMode;
    logEvent(comp, "%s: initialized at t = %g s", function, comp->time);
    return OK;
}

void updateValues(ModelInstance *comp) {
    if (!comp->isDirtyValues) return;
    if (comp->state & (Instantiated | InitializationMode)) initialize(&comp->modelData);
    calculateDerivatives(&comp->modelData, comp->time);
    calculateOutputs(&comp->modelData, comp->time);
    comp->isDirtyValues = false;
}

static const VariableInfo *lookup(ModelInstance *comp, const char *function, unsigned vr,
                                  VariableType type) {
    if (vr < 1 || vr > N_VARIABLES) {
        logError(comp, "%s: unknown value reference %u (expected 1 to %d)", function, vr,
                 N_VARIABLES);
        return NULL;
    }
    if (VARIABLES[vr - 1].type != type) {
        logError(comp, "%s: %s (value reference %u) is a %s variable, not %s", function,
                 VARIABLES[vr - 1].name, vr, TYPE_NAMES[VARIABLES[vr - 1].type],
                 TYPE_NAMES[type]);
        return NULL;
    }
    return &VARIABLES[vr - 1];
}

static int settableIn(const VariableInfo *v) {
    int states = Instantiated | InitializationMode;
    return v->causality == Input ? states | EventMode | ContinuousTimeMode | StepMode : states;
}

/* May `v` be set to `value` now? Checks the state, then finite, > 0, [min, max]. */
static bool settable(ModelInstance *comp, const char *function, const VariableInfo *v,
                     double value) {
    if (v->causality != Input && v->causality != Parameter) {
        logError(comp, "%s: %s is %s and cannot be set", function, v->name,
                 v->causality == Output ? "an output" : "a local variable");
        return false;
    }
    if (!allowedIn(comp, function, v->name, settableIn(v))) return false;
    if (!isfinite(value))
        logError(comp, "%s: %s = %g: expected a finite value", function, v->name, value);
    else if (v->positive && !(value > 0))
        logError(comp, "%s: %s = %g: expected a value > 0", function, v->name, value);
    else if (value < v->min)
        logError(comp, "%s: %s = %g: expected a value >= %g", function, v->name, value, v->min);
    else if (value > v->max)
        logError(comp, "%s: %s = %g: expected a value <= %g", function, v->name, value, v->max);
    else
        return true;
    return false;
}

Status getFloat64(ModelInstance *comp, const char *function, unsigned vr, double *value) {
    const VariableInfo *v = lookup(comp, function, vr, TypeFloat64);
    if (!v) return Error;
    updateValues(comp);
    *value = *(const double *)fieldOf(comp, v->offset);
    return OK;
}

Status setFloat64(ModelInstance *comp, const char *function, unsigned vr, double value) {
    const VariableInfo *v = lookup(comp, function, vr, TypeFloat64);
    if (!v || !settable(comp, function, v, value)) return Error;
    *(double *)fieldOf(comp, v->offset) = value;
    comp->isDirtyValues = true;
    return OK;
}

Status getInt32(ModelInstance *comp, const char *function, unsigned vr, int32_t *value) {
    const VariableInfo *v = lookup(comp, function, vr, TypeInt32);
    if (!v) return Error;
    updateValues(comp);
    *value = *(const int32_t *)fieldOf(comp, v->offset);
    return OK;
}

Status setInt32(ModelInstance *comp, const char *function, unsigned vr, int32_t value) {
    const VariableInfo *v = lookup(comp, function, vr, TypeInt32);
    if (!v || !settable(comp, function, v, (double)value)) return Error;
    *(int32_t *)fieldOf(comp, v->offset) = value;
    comp->isDirtyValues = true;
    return OK;
}

Status noVariablesOfType(ModelInstance *comp, const char *function, const char *type, size_t n) {
    if (n == 0) return OK;
    logError(comp, "%s: the model has no %s variables", function, type);
    return Error;
}

Status unsupported(ModelInstance *comp, const char *function) {
    logError(comp, "%s: not supported by this FMU", function);
    return Error;
}

void readStates(const ModelInstance *comp, double x[]) {
    for (int i = 0; i < N_STATES; i++)
        x[i] = *(const double *)((const char *)&comp->modelData + STATE_OFFSETS[i]);
}

void writeStates(ModelInstance *comp, const double x[]) {
    for (int i = 0; i < N_STATES; i++) *(double *)fieldOf(comp, STATE_OFFSETS[i]) = x[i];
}

void readDerivatives(const ModelInstance *comp, double dx[]) {
    for (int i = 0; i < N_STATES; i++)
        dx[i] = *(const double *)((const char *)&comp->modelData + DERIVATIVE_OFFSETS[i]);
}

void getContinuousStates(ModelInstance *comp, double x[]) {
    updateValues(comp);
    readStates(comp, x);
}

Status setContinuousStates(ModelInstance *comp, const char *function, const double x[]) {
    for (int i = 0; i < N_STATES; i++) {
        if (isfinite(x[i])) continue;
        logError(comp, "%s: state %d = %g: expected a finite value", function, i, x[i]);
        return Error;
    }
    writeStates(comp, x);
    comp->isDirtyValues = true;
    return OK;
}

void getDerivatives(ModelInstance *comp, double dx[]) {
    updateValues(comp);
    readDerivatives(comp, dx);
}
