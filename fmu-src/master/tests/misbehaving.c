/* A controller FMU that misbehaves on purpose, for the tests of the worker
 * pool (tests/isolate.rs): it answers every get with zeros (engine off, no
 * machine power) and, by MODE, at t >= 5 s
 *   1: aborts (SIGABRT),   2: dereferences NULL (SIGSEGV),
 *   3: hangs,              4: nothing: it shares one buffer among all its
 *      instances in the process (found through the process' environment,
 *      as an embedded interpreter is shared by every copy of a library)
 *      and frees it with each: a double free where two instances live in
 *      one process, harmless alone.
 * The fmi2 types are spelled out (no headers needed). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef void *fmi2Component;
typedef int fmi2Status;
typedef int fmi2Boolean;
typedef unsigned int fmi2ValueReference;

#include <stdio.h>

/* The process-wide buffer of MODE 4 (shared by every loaded copy). */
static char *shared_buffer(void) {
    const char *at = getenv("MISBEHAVING_SHARED");
    if (at) return (char *)(size_t)strtoull(at, 0, 16);
    char *p = malloc(64);
    char text[32];
    snprintf(text, sizeof text, "%zx", (size_t)p);
    setenv("MISBEHAVING_SHARED", text, 1);
    return p;
}

fmi2Component fmi2Instantiate(const char *name, int type, const char *guid, const char *res,
                              const void *functions, fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)type; (void)guid; (void)res; (void)functions; (void)visible; (void)logging;
#if MODE == 4
    return shared_buffer();
#else
    return malloc(8);
#endif
}
void fmi2FreeInstance(fmi2Component c) {
#if MODE == 4
    free(c); /* every instance frees the one buffer */
#else
    free(c);
#endif
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, double b, double d, fmi2Boolean e, double f) {
    (void)c; (void)a; (void)b; (void)d; (void)e; (void)f; return 0;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2DoStep(fmi2Component c, double t, double h, fmi2Boolean no_prior) {
    (void)c; (void)h; (void)no_prior;
    if (t >= 5.0) {
#if MODE == 1
        abort();
#elif MODE == 2
        *(volatile int *)0 = 1;
#elif MODE == 3
        for (;;) sleep(1);
#endif
    }
    return 0;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, double *v) {
    (void)c; (void)vr; memset(v, 0, n * sizeof *v); return 0;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, const double *v) {
    (void)c; (void)vr; (void)n; (void)v; return 0;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference *vr, size_t n, int *v) {
    (void)c; (void)vr; memset(v, 0, n * sizeof *v); return 0;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference *vr, size_t n, const int *v) {
    (void)c; (void)vr; (void)n; (void)v; return 0;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference *vr, size_t n, fmi2Boolean *v) {
    (void)c; (void)vr; memset(v, 0, n * sizeof *v); return 0;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference *vr, size_t n, const fmi2Boolean *v) {
    (void)c; (void)vr; (void)n; (void)v; return 0;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference *vr, size_t n, const char *const *v) {
    (void)c; (void)vr; (void)n; (void)v; return 0;
}
