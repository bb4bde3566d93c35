/* A minimal FMI 2 co-simulation host for tests/fmu_platforms.rs, built for the platform under
 * test (gcc for linux64, x86_64-w64-mingw32-gcc for win64 under Wine, aarch64-linux-gnu-gcc for
 * aarch64-linux under qemu-user), so that every platform's binary runs the same call sequence:
 *
 *   fmi2_host LIBRARY RESOURCE_URI GUID UNBALANCE_VR OUTPUT_VR[,OUTPUT_VR...]
 *
 * instantiate (RESOURCE_URI as given: file:///Z:/... under Wine), unbalance = 2e-4, setup,
 * initialise, 100 steps of 1e-4 s with the FMU state saved after step 50, then the state restored
 * and steps 51..100 again. It prints "step K v1 v2 ..." (%.17g) after every step of the first run,
 * "restored identical" when the rerun's outputs equal the first run's bit for bit, and "done".
 * Exit status: 0, or 1 with the failing call named on stderr. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>
#ifdef _WIN32
#include <windows.h>
#define LOAD(p) ((void *)LoadLibraryA(p))
#define SYM(h, n) ((void *)GetProcAddress((HMODULE)(h), (n)))
#else
#include <dlfcn.h>
#define LOAD(p) dlopen((p), RTLD_NOW | RTLD_LOCAL)
#define SYM(h, n) dlsym((h), (n))
#endif

typedef void *Component;
typedef unsigned int Vr;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*release)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} Callbacks;

typedef Component (*InstantiateFn)(const char *, int, const char *, const char *, const Callbacks *, int, int);
typedef int (*SetupFn)(Component, int, double, double, int, double);
typedef int (*PhaseFn)(Component);
typedef int (*RealFn)(Component, const Vr *, size_t, double *);
typedef int (*SetRealFn)(Component, const Vr *, size_t, const double *);
typedef int (*StepFn)(Component, double, double, int);
typedef int (*StateFn)(Component, void **);
typedef int (*SetStateFn)(Component, void *);
typedef int (*FreeStateFn)(Component, void **);
typedef void (*FreeFn)(Component);

static void logger(void *env, const char *name, int status, const char *category, const char *message, ...) {
    (void)env;
    fprintf(stderr, "[%s %d %s] %s\n", name, status, category, message);
}

static void *need(void *lib, const char *name) {
    void *f = SYM(lib, name);
    if (!f) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(1);
    }
    return f;
}

#define CHECK(call, what)                                     \
    do {                                                      \
        int s_ = (call);                                      \
        if (s_ != 0) {                                        \
            fprintf(stderr, "%s returned %d\n", (what), s_); \
            return 1;                                         \
        }                                                     \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: fmi2_host LIBRARY RESOURCE_URI GUID UNBALANCE_VR OUTPUT_VRS\n");
        return 2;
    }
    void *lib = LOAD(argv[1]);
    if (!lib) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 1;
    }
    InstantiateFn instantiate = (InstantiateFn)need(lib, "fmi2Instantiate");
    SetupFn setup = (SetupFn)need(lib, "fmi2SetupExperiment");
    PhaseFn enter = (PhaseFn)need(lib, "fmi2EnterInitializationMode");
    PhaseFn exit_init = (PhaseFn)need(lib, "fmi2ExitInitializationMode");
    PhaseFn terminate = (PhaseFn)need(lib, "fmi2Terminate");
    RealFn get_real = (RealFn)need(lib, "fmi2GetReal");
    SetRealFn set_real = (SetRealFn)need(lib, "fmi2SetReal");
    StepFn do_step = (StepFn)need(lib, "fmi2DoStep");
    StateFn get_state = (StateFn)need(lib, "fmi2GetFMUstate");
    SetStateFn set_state = (SetStateFn)need(lib, "fmi2SetFMUstate");
    FreeStateFn free_state = (FreeStateFn)need(lib, "fmi2FreeFMUstate");
    FreeFn free_instance = (FreeFn)need(lib, "fmi2FreeInstance");

    Vr outputs[64];
    size_t n = 0;
    for (char *p = strtok(argv[5], ","); p && n < 64; p = strtok(NULL, ",")) outputs[n++] = (Vr)strtoul(p, NULL, 10);
    Vr unbalance = (Vr)strtoul(argv[4], NULL, 10);

    Callbacks cb = {logger, calloc, free, NULL, NULL};
    Component c = instantiate("platform-test", 1, argv[3], argv[2], &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate returned NULL for %s\n", argv[2]);
        return 1;
    }
    double u = 2e-4;
    CHECK(set_real(c, &unbalance, 1, &u), "fmi2SetReal(unbalance)");
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    CHECK(enter(c), "fmi2EnterInitializationMode");
    CHECK(exit_init(c), "fmi2ExitInitializationMode");

    const double h = 1e-4;
    double first[64], again[64];
    void *saved = NULL;
    for (int k = 1; k <= 100; k++) {
        CHECK(do_step(c, (k - 1) * h, h, 1), "fmi2DoStep");
        CHECK(get_real(c, outputs, n, first), "fmi2GetReal");
        printf("step %d", k);
        for (size_t i = 0; i < n; i++) printf(" %.17g", first[i]);
        printf("\n");
        if (k == 50) CHECK(get_state(c, &saved), "fmi2GetFMUstate");
    }
    CHECK(set_state(c, saved), "fmi2SetFMUstate");
    for (int k = 51; k <= 100; k++) CHECK(do_step(c, (k - 1) * h, h, 1), "fmi2DoStep (after the restore)");
    CHECK(get_real(c, outputs, n, again), "fmi2GetReal (after the restore)");
    if (memcmp(first, again, n * sizeof(double)) != 0) {
        fprintf(stderr, "the run from the restored state differs from the first\n");
        return 1;
    }
    printf("restored identical\n");
    CHECK(free_state(c, &saved), "fmi2FreeFMUstate");
    CHECK(terminate(c), "fmi2Terminate");
    free_instance(c);
    printf("done\n");
    return 0;
}
