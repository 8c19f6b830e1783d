/* The interface between the shared FMI glue (fmus/common) and one model.
 *
 * A model is a folder with config.h (model identifier, capability flags, SOLVER_STEP, the
 * ModelData struct whose fields are the variables) and model.c (the equations: the three
 * functions declared at the end of this file). Its variables.toml generates
 * modelDescription.h: the ValueReference enum, the variable table MODEL_VARIABLES and the
 * state table MODEL_STATES, from which the glue gets, sets, checks and integrates the
 * variables generically. fmi2Functions.c and fmi3Functions.c are thin wrappers over the
 * version-neutral functions declared here (instance.c, solver.c).
 */
#ifndef MODEL_H
#define MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "config.h"

/* The same numbers as fmi2Status and fmi3Status. */
typedef enum { OK, Warning, Discard, Error, Fatal } Status;

typedef enum { ModelExchange, CoSimulation } InterfaceType;

/* Instance states, as bits, so that a set of allowed states is one mask (see allowedIn). */
typedef enum {
    StartAndEnd        = 1 << 0,
    Instantiated       = 1 << 1,
    InitializationMode = 1 << 2,
    EventMode          = 1 << 3,
    ContinuousTimeMode = 1 << 4,
    StepMode           = 1 << 5,
    Terminated         = 1 << 6,
} ModelState;

/* The states in which values may be read. */
#define READABLE (Instantiated | InitializationMode | EventMode | ContinuousTimeMode | \
                  StepMode | Terminated)

typedef enum { TypeFloat64, TypeInt32 } VariableType;
typedef enum { Input, Output, Parameter, Local } Causality;

/* One row of MODEL_VARIABLES; the value reference is the row's index + 1. */
typedef struct {
    const char *name;
    VariableType type;
    Causality causality;
    size_t offset;          /* of the variable's field in ModelData */
    double start, min, max; /* min and max are inclusive bounds, checked on every set */
    bool hasStart;
    bool positive;          /* the value must be > 0 */
} VariableInfo;

/* A function pointer type to hold the importer's logger until its own wrapper casts it back. */
typedef void (*GenericFunction)(void);

struct ModelInstance;
typedef void LogAdapter(const struct ModelInstance *comp, Status status, const char *category,
                        const char *message);

typedef struct ModelInstance {
    char *instanceName;
    InterfaceType type;
    ModelState state;
    double startTime;
    double time;           /* Co-Simulation: startTime + nSteps * solver step, never summed */
    uint64_t nSteps;       /* solver steps taken since startTime */
    bool loggingOn;
    bool isDirtyValues;    /* outputs and derivatives must be recalculated before a get */
    LogAdapter *logAdapter;     /* calls logger with the arguments of its FMI version */
    GenericFunction logger;     /* the importer's callback */
    void *environment;          /* the importer's instance environment */
    ModelData modelData;
} ModelInstance;

/* instance.c: life cycle, logging, state checks, values */
/* `token` is the importer's GUID (FMI 2.0) or instantiation token (FMI 3.0): `tokenName`
 * says which, for the message when it does not match. */
ModelInstance *createInstance(const char *function, const char *instanceName,
                              InterfaceType type, const char *token, const char *tokenName,
                              bool loggingOn,
                              LogAdapter *logAdapter, GenericFunction logger, void *environment);
void freeInstance(ModelInstance *comp);
void resetInstance(ModelInstance *comp);
void logMessage(const ModelInstance *comp, Status status, const char *category,
                const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
#define logError(comp, ...) logMessage((comp), Error, "logStatusError", __VA_ARGS__)
#define logEvent(comp, ...) \
    do { if ((comp)->loggingOn) logMessage((comp), OK, "logEvents", __VA_ARGS__); } while (0)

bool allowedIn(ModelInstance *comp, const char *function, const char *variable, int states);
bool validArray(ModelInstance *comp, const char *function, const char *argument,
                const void *array, size_t n);
bool validCount(ModelInstance *comp, const char *function, const char *argument,
                size_t n, size_t expected);
Status enterInitializationMode(ModelInstance *comp, const char *function, double startTime);
Status exitInitializationMode(ModelInstance *comp, const char *function);
Status getFloat64(ModelInstance *comp, const char *function, unsigned vr, double *value);
Status setFloat64(ModelInstance *comp, const char *function, unsigned vr, double value);
Status getInt32(ModelInstance *comp, const char *function, unsigned vr, int32_t *value);
Status setInt32(ModelInstance *comp, const char *function, unsigned vr, int32_t value);
Status noVariablesOfType(ModelInstance *comp, const char *function, const char *type, size_t n);
Status unsupported(ModelInstance *comp, const char *function);
void updateValues(ModelInstance *comp);
void readStates(const ModelInstance *comp, double x[]);        /* no recalculation */
void writeStates(ModelInstance *comp, const double x[]);
void readDerivatives(const ModelInstance *comp, double dx[]);
void getContinuousStates(ModelInstance *comp, double x[]);     /* recalculates if needed */
Status setContinuousStates(ModelInstance *comp, const char *function, const double x[]);
void getDerivatives(ModelInstance *comp, double dx[]);

/* solver.c: Co-Simulation in steps of SOLVER_STEP: fixed-step RK4 over the model's
 * derivatives, or, when config.h defines DISCRETE_STEP, one update of its discrete states
 * per step (a sampled controller). */
Status doStep(ModelInstance *comp, const char *function, double currentCommunicationPoint,
              double communicationStepSize);

/* model.c: the equations */

/* Set the states from the parameters (initial state) and precompute what depends on the
 * parameters only. Called in Instantiated and InitializationMode whenever a value changed. */
void initialize(ModelData *m);

/* The state derivatives (the fields named in MODEL_STATES) from the states, inputs and
 * parameters at time `time`. */
void calculateDerivatives(ModelData *m, double time);

/* The outputs that are not states, from the states, inputs and parameters. */
void calculateOutputs(ModelData *m, double time);

#ifdef DISCRETE_STEP
/* A sampled model (config.h: DISCRETE_STEP): advance its discrete states from `time` to
 * `time + h`, from the outputs just calculated at `time` with the inputs held. Returns NULL,
 * or why the states cannot advance (doStep then fails and logs it with the time). */
const char *updateDiscreteStates(ModelData *m, double time, double h);
#endif

#ifdef CHECK_PARAMETERS
/* Checks across parameters that min, max and positive cannot express (config.h:
 * CHECK_PARAMETERS), run when initialisation ends. Returns false after writing what is wrong
 * and what was expected into message. */
bool checkParameters(const ModelData *m, char *message, size_t size);
#endif

#endif
