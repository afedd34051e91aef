/* The toy of toy_me.c as an FMI 3.0 Model Exchange FMU (fmi3FunctionTypes.h of FMI 3.0.2), for
 * the host's tests (host/tests/euler.rs): x' = -x from x = 1, the event indicator x - 0.995,
 * a time event at t = 0.0105 that doubles x. Value references: 0 time, 1 x (also the output),
 * 2 der(x), 3 the event indicator. The Co-Simulation and FMU-state functions the host resolves
 * are there only as refusals. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct {
    double t, x, te;
    bool te_pending;
} Toy;

enum { OK = 0, ERROR = 3 };

static void reset(Toy *s) {
    s->t = 0.0;
    s->x = 1.0;
    s->te = 0.0105;
    s->te_pending = true;
}

const char *fmi3GetVersion(void) { return "3.0"; }
int fmi3SetDebugLogging(void *c, bool on, size_t n, const char *const *cats) { return OK; }
void *fmi3InstantiateModelExchange(const char *name, const char *token, const char *resources,
                                   bool visible, bool logging_on, void *env, void *log) {
    Toy *s = calloc(1, sizeof(Toy));
    if (s) reset(s);
    return s;
}
void *fmi3InstantiateCoSimulation() { return NULL; }
void fmi3FreeInstance(void *c) { free(c); }
int fmi3EnterInitializationMode(void *c, bool tol_defined, double tol, double start,
                                bool stop_defined, double stop) {
    ((Toy *)c)->t = start;
    return OK;
}
int fmi3ExitInitializationMode(void *c) { return OK; }
int fmi3Terminate(void *c) { return OK; }
int fmi3Reset(void *c) {
    reset(c);
    return OK;
}
int fmi3GetFloat64(void *c, const uint32_t *vr, size_t n, double *v, size_t nv) {
    Toy *s = c;
    if (nv != n) return ERROR;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: v[i] = s->t; break;
        case 1: v[i] = s->x; break;
        case 2: v[i] = -s->x; break;
        case 3: v[i] = s->x - 0.995; break;
        default: return ERROR;
        }
    }
    return OK;
}
#define NONE_OF(name, type) \
    int name(void *c, const uint32_t *vr, size_t n, type v, size_t nv) { return n == 0 ? OK : ERROR; }
NONE_OF(fmi3GetInt32, int32_t *)
NONE_OF(fmi3GetInt64, int64_t *)
NONE_OF(fmi3GetBoolean, bool *)
NONE_OF(fmi3SetFloat64, const double *)
NONE_OF(fmi3SetInt32, const int32_t *)
NONE_OF(fmi3SetInt64, const int64_t *)
NONE_OF(fmi3SetBoolean, const bool *)
#define REFUSED(name) \
    int name() { return ERROR; }
REFUSED(fmi3GetFMUState)
REFUSED(fmi3SetFMUState)
REFUSED(fmi3FreeFMUState)
REFUSED(fmi3SerializedFMUStateSize)
REFUSED(fmi3SerializeFMUState)
REFUSED(fmi3DeserializeFMUState)
REFUSED(fmi3DoStep)

int fmi3EnterEventMode(void *c) { return OK; }
int fmi3UpdateDiscreteStates(void *c, bool *need_update, bool *terminate, bool *nominals_changed,
                             bool *values_changed, bool *next_defined, double *next) {
    Toy *s = c;
    *need_update = false;
    *terminate = false;
    *nominals_changed = false;
    *values_changed = false;
    if (s->te_pending && s->t >= s->te) {
        s->x *= 2.0;
        s->te_pending = false;
        *values_changed = true;
    }
    *next_defined = s->te_pending;
    *next = s->te;
    return OK;
}
int fmi3EnterContinuousTimeMode(void *c) { return OK; }
int fmi3CompletedIntegratorStep(void *c, bool no_prior, bool *enter_event_mode, bool *terminate) {
    *enter_event_mode = false;
    *terminate = false;
    return OK;
}
int fmi3SetTime(void *c, double t) {
    ((Toy *)c)->t = t;
    return OK;
}
int fmi3SetContinuousStates(void *c, const double *x, size_t nx) {
    if (nx != 1) return ERROR;
    ((Toy *)c)->x = x[0];
    return OK;
}
int fmi3GetContinuousStateDerivatives(void *c, double *dx, size_t nx) {
    if (nx != 1) return ERROR;
    dx[0] = -((Toy *)c)->x;
    return OK;
}
int fmi3GetEventIndicators(void *c, double *z, size_t ni) {
    if (ni != 1) return ERROR;
    z[0] = ((Toy *)c)->x - 0.995;
    return OK;
}
int fmi3GetContinuousStates(void *c, double *x, size_t nx) {
    if (nx != 1) return ERROR;
    x[0] = ((Toy *)c)->x;
    return OK;
}
int fmi3GetNominalsOfContinuousStates(void *c, double *x, size_t nx) {
    if (nx != 1) return ERROR;
    x[0] = 1.0;
    return OK;
}
int fmi3GetNumberOfEventIndicators(void *c, size_t *n) {
    *n = 1;
    return OK;
}
int fmi3GetNumberOfContinuousStates(void *c, size_t *n) {
    *n = 1;
    return OK;
}
