/* A toy FMI 2.0 Model Exchange FMU for the host's tests (host/tests/euler.rs), written from
 * fmi2FunctionTypes.h of FMI 2.0.4: one state x with der(x) = -x from x = 1, an event
 * indicator x - 0.995 (a state event when x falls through 0.995), and a time event at
 * t = 0.0105 that doubles x (valuesOfContinuousStatesChanged). Value references: 0 time,
 * 1 x (also the output), 2 der(x). The functions of Co-Simulation and of FMU states are there
 * only as refusals, since a host resolves all of them. */
#include <stddef.h>
#include <stdlib.h>

typedef struct {
    double t, x, te;
    int te_pending;
} Toy;

typedef struct {
    int new_discrete_states_needed, terminate_simulation, nominals_changed, values_changed,
        next_event_time_defined;
    double next_event_time;
} EventInfo;

enum { OK = 0, ERROR = 3 };

static void reset(Toy *s) {
    s->t = 0.0;
    s->x = 1.0;
    s->te = 0.0105;
    s->te_pending = 1;
}

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
int fmi2SetDebugLogging(void *c, int on, size_t n, const char *const *cats) { return OK; }
void *fmi2Instantiate(const char *name, int type, const char *guid, const char *resources,
                      const void *callbacks, int visible, int logging_on) {
    if (type != 0) return NULL; /* Model Exchange only */
    Toy *s = calloc(1, sizeof(Toy));
    if (s) reset(s);
    return s;
}
void fmi2FreeInstance(void *c) { free(c); }
int fmi2SetupExperiment(void *c, int tol_defined, double tol, double start, int stop_defined,
                        double stop) {
    ((Toy *)c)->t = start;
    return OK;
}
int fmi2EnterInitializationMode(void *c) { return OK; }
int fmi2ExitInitializationMode(void *c) { return OK; }
int fmi2Terminate(void *c) { return OK; }
int fmi2Reset(void *c) {
    reset(c);
    return OK;
}
int fmi2GetReal(void *c, const unsigned *vr, size_t n, double *v) {
    Toy *s = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: v[i] = s->t; break;
        case 1: v[i] = s->x; break;
        case 2: v[i] = -s->x; break;
        default: return ERROR;
        }
    }
    return OK;
}
#define NONE_OF(name, type) \
    int name(void *c, const unsigned *vr, size_t n, type v) { return n == 0 ? OK : ERROR; }
NONE_OF(fmi2GetInteger, int *)
NONE_OF(fmi2GetBoolean, int *)
NONE_OF(fmi2GetString, const char **)
NONE_OF(fmi2SetReal, const double *)
NONE_OF(fmi2SetInteger, const int *)
NONE_OF(fmi2SetBoolean, const int *)
NONE_OF(fmi2SetString, const char *const *)
#define REFUSED(name) \
    int name() { return ERROR; }
REFUSED(fmi2GetFMUstate)
REFUSED(fmi2SetFMUstate)
REFUSED(fmi2FreeFMUstate)
REFUSED(fmi2SerializedFMUstateSize)
REFUSED(fmi2SerializeFMUstate)
REFUSED(fmi2DeSerializeFMUstate)
REFUSED(fmi2GetDirectionalDerivative)
REFUSED(fmi2SetRealInputDerivatives)
REFUSED(fmi2GetRealOutputDerivatives)
REFUSED(fmi2DoStep)
REFUSED(fmi2CancelStep)
REFUSED(fmi2GetStatus)
REFUSED(fmi2GetRealStatus)
REFUSED(fmi2GetIntegerStatus)
REFUSED(fmi2GetBooleanStatus)
REFUSED(fmi2GetStringStatus)

int fmi2EnterEventMode(void *c) { return OK; }
int fmi2NewDiscreteStates(void *c, EventInfo *info) {
    Toy *s = c;
    info->new_discrete_states_needed = 0;
    info->terminate_simulation = 0;
    info->nominals_changed = 0;
    info->values_changed = 0;
    if (s->te_pending && s->t >= s->te) {
        s->x *= 2.0;
        s->te_pending = 0;
        info->values_changed = 1;
    }
    info->next_event_time_defined = s->te_pending;
    info->next_event_time = s->te;
    return OK;
}
int fmi2EnterContinuousTimeMode(void *c) { return OK; }
int fmi2CompletedIntegratorStep(void *c, int no_prior, int *enter_event_mode, int *terminate) {
    *enter_event_mode = 0;
    *terminate = 0;
    return OK;
}
int fmi2SetTime(void *c, double t) {
    ((Toy *)c)->t = t;
    return OK;
}
int fmi2SetContinuousStates(void *c, const double *x, size_t nx) {
    if (nx != 1) return ERROR;
    ((Toy *)c)->x = x[0];
    return OK;
}
int fmi2GetDerivatives(void *c, double *dx, size_t nx) {
    if (nx != 1) return ERROR;
    dx[0] = -((Toy *)c)->x;
    return OK;
}
int fmi2GetEventIndicators(void *c, double *z, size_t ni) {
    if (ni != 1) return ERROR;
    z[0] = ((Toy *)c)->x - 0.995;
    return OK;
}
int fmi2GetContinuousStates(void *c, double *x, size_t nx) {
    if (nx != 1) return ERROR;
    x[0] = ((Toy *)c)->x;
    return OK;
}
int fmi2GetNominalsOfContinuousStates(void *c, double *x, size_t nx) {
    if (nx != 1) return ERROR;
    x[0] = 1.0;
    return OK;
}
