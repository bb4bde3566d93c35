/* A minimal FMI 2 / FMI 3 co-simulation host for tests/fmu_platforms.rs, built for the platform
 * under test (gcc for linux64, x86_64-w64-mingw32-gcc for win64 under Wine, aarch64-linux-gnu-gcc
 * for aarch64-linux under qemu-user), so that every platform's binary runs the same call sequence:
 *
 *   fmi_host 2|3 LIBRARY RESOURCES GUID UNBALANCE_VR OUTPUT_VR[,OUTPUT_VR...]
 *
 * instantiate (FMI 2: RESOURCES is the URI, file:///Z:/... under Wine; FMI 3: the native path),
 * unbalance = 2e-4, (FMI 2: setup,) initialise, 100 steps of 1e-4 s with the FMU state saved after
 * step 50, then the state restored and steps 51..100 again. It prints "step K v1 v2 ..." (%.17g) after every step of the first run,
 * "restored identical" when the rerun's outputs equal the first run's bit for bit, and "done".
 * Exit status: 0, or 1 with the failing call named on stderr. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>
#include <stdbool.h>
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

typedef void (*Log3Fn)(void *, int, const char *, const char *);
typedef Component (*Instantiate3Fn)(const char *, const char *, const char *, bool, bool, bool, bool, const Vr *, size_t,
                                    void *, Log3Fn, void *);
typedef int (*Enter3Fn)(Component, bool, double, double, bool, double);
typedef int (*Real3Fn)(Component, const Vr *, size_t, double *, size_t);
typedef int (*SetReal3Fn)(Component, const Vr *, size_t, const double *, size_t);
typedef int (*Step3Fn)(Component, double, double, bool, bool *, bool *, bool *, double *);

static void logger3(void *env, int status, const char *category, const char *message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, category, message);
}

/* The FMI 3 entry points behind the FMI 2 signatures main() calls (the host runs one version). */
static void *lib3;
static int get3(Component c, const Vr *vr, size_t n, double *v) { return ((Real3Fn)SYM(lib3, "fmi3GetFloat64"))(c, vr, n, v, n); }
static int set3(Component c, const Vr *vr, size_t n, const double *v) { return ((SetReal3Fn)SYM(lib3, "fmi3SetFloat64"))(c, vr, n, v, n); }
static int step3(Component c, double t, double h, int no_prior) {
    bool event = false, terminate = false, early = false;
    double last = 0.0;
    int s = ((Step3Fn)SYM(lib3, "fmi3DoStep"))(c, t, h, no_prior != 0, &event, &terminate, &early, &last);
    return s != 0 ? s : (terminate ? 100 : 0);
}
static int enter3(Component c) { return ((Enter3Fn)SYM(lib3, "fmi3EnterInitializationMode"))(c, false, 0.0, 0.0, false, 0.0); }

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
    if (argc != 7 || (strcmp(argv[1], "2") != 0 && strcmp(argv[1], "3") != 0)) {
        fprintf(stderr, "usage: fmi_host 2|3 LIBRARY RESOURCES GUID UNBALANCE_VR OUTPUT_VRS\n");
        return 2;
    }
    bool fmi3 = argv[1][0] == '3';
    argv++;
    void *lib = LOAD(argv[1]);
    if (!lib) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 1;
    }
    const char *p = fmi3 ? "fmi3" : "fmi2";
    char name[64];
#define NAMED(suffix) (snprintf(name, sizeof name, "%s%s", p, (suffix)), name)
    SetupFn setup = fmi3 ? NULL : (SetupFn)need(lib, "fmi2SetupExperiment");
    PhaseFn exit_init = (PhaseFn)need(lib, NAMED("ExitInitializationMode"));
    PhaseFn terminate = (PhaseFn)need(lib, NAMED("Terminate"));
    StateFn get_state = (StateFn)need(lib, fmi3 ? "fmi3GetFMUState" : "fmi2GetFMUstate");
    SetStateFn set_state = (SetStateFn)need(lib, fmi3 ? "fmi3SetFMUState" : "fmi2SetFMUstate");
    FreeStateFn free_state = (FreeStateFn)need(lib, fmi3 ? "fmi3FreeFMUState" : "fmi2FreeFMUstate");
    FreeFn free_instance = (FreeFn)need(lib, NAMED("FreeInstance"));
    PhaseFn enter;
    RealFn get_real;
    SetRealFn set_real;
    StepFn do_step;
    if (fmi3) {
        lib3 = lib;
        need(lib, "fmi3GetFloat64"), need(lib, "fmi3SetFloat64"), need(lib, "fmi3DoStep"), need(lib, "fmi3EnterInitializationMode");
        enter = enter3, get_real = get3, set_real = set3, do_step = step3;
    } else {
        enter = (PhaseFn)need(lib, "fmi2EnterInitializationMode");
        get_real = (RealFn)need(lib, "fmi2GetReal");
        set_real = (SetRealFn)need(lib, "fmi2SetReal");
        do_step = (StepFn)need(lib, "fmi2DoStep");
    }

    Vr outputs[64];
    size_t n = 0;
    for (char *p = strtok(argv[5], ","); p && n < 64; p = strtok(NULL, ",")) outputs[n++] = (Vr)strtoul(p, NULL, 10);
    Vr unbalance = (Vr)strtoul(argv[4], NULL, 10);

    Callbacks cb = {logger, calloc, free, NULL, NULL};
    Component c = fmi3 ? ((Instantiate3Fn)need(lib, "fmi3InstantiateCoSimulation"))(
                             "platform-test", argv[3], argv[2], false, false, false, false, NULL, 0, NULL, logger3, NULL)
                       : ((InstantiateFn)need(lib, "fmi2Instantiate"))("platform-test", 1, argv[3], argv[2], &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "%sInstantiate returned NULL for %s\n", p, argv[2]);
        return 1;
    }
    double u = 2e-4;
    CHECK(set_real(c, &unbalance, 1, &u), "SetReal/SetFloat64(unbalance)");
    if (setup) CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    CHECK(enter(c), "EnterInitializationMode");
    CHECK(exit_init(c), "ExitInitializationMode");

    const double h = 1e-4;
    double first[64], again[64];
    void *saved = NULL;
    for (int k = 1; k <= 100; k++) {
        CHECK(do_step(c, (k - 1) * h, h, 1), "DoStep");
        CHECK(get_real(c, outputs, n, first), "GetReal");
        printf("step %d", k);
        for (size_t i = 0; i < n; i++) printf(" %.17g", first[i]);
        printf("\n");
        if (k == 50) CHECK(get_state(c, &saved), "GetFMUstate");
    }
    CHECK(set_state(c, saved), "SetFMUstate");
    for (int k = 51; k <= 100; k++) CHECK(do_step(c, (k - 1) * h, h, 1), "DoStep (after the restore)");
    CHECK(get_real(c, outputs, n, again), "GetReal (after the restore)");
    if (memcmp(first, again, n * sizeof(double)) != 0) {
        fprintf(stderr, "the run from the restored state differs from the first\n");
        return 1;
    }
    printf("restored identical\n");
    CHECK(free_state(c, &saved), "FreeFMUstate");
    CHECK(terminate(c), "Terminate");
    free_instance(c);
    printf("done\n");
    return 0;
}
