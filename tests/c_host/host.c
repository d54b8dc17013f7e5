/*
 * A minimal FMI 2.0 co-simulation host in plain C, for tests/test_c_host.py.
 *
 * It loads an extracted FMU's shared library with dlopen, instantiates it with the resources URI,
 * sets parameters in initialisation mode, steps a harmonic road x0(t) = A sin(2 pi f t) and prints
 * the outputs.  Nothing here knows about Python: what pythonfmu needs from a C host (libpython
 * loaded globally, the right Python prefix) comes from the environment the test sets up.
 *
 * Timing (the same as fosusp_fmu.fmu_runner.FmuSession.run): at every communication point t_k the
 * host sets x0 = x0(t_k) and reads the outputs, then sets x0 = x0(t_k + h/2), the value held over
 * [t_k, t_k + h], and calls fmi2DoStep(t_k, h) with t_k = k h.
 *
 * Usage:
 *   host UNZIP_DIR GUID INSTANCE_NAME STEP N_STEPS AMPLITUDE FREQUENCY X0_VR OUT_VRS [options]
 *     OUT_VRS        comma-separated value references of the Real outputs to print
 *   options:
 *     --real VR=VALUE   set a Real in initialisation mode (repeatable)
 *     --int VR=VALUE    set an Integer in initialisation mode (repeatable)
 *     --refuse-at K     at step K first try to hold x0 = 1e4 m (beyond the allowed 1000 m): the FMU must
 *                       answer fmi2Discard, after which the host holds the proper value and steps again
 *                       (repeatable)
 *     --no-logging      instantiate with loggingOn = fmi2False
 *     --resources-uri U fmuResourceLocation to pass (default file://UNZIP_DIR/resources)
 *     --libpython PATH  dlopen PATH with RTLD_GLOBAL before the FMU: the in-program alternative to
 *                       LD_PRELOAD for making libpython's symbols visible to the FMU's library
 *     --model-identifier ID  load binaries/<platform>/ID.<so|dll> (default SAFOIBSuspension)
 *     --timing          print only the last DATA line, then "ELAPSED wall cpu": the wall-clock and the
 *                       processor seconds (C clock()) of the stepping loop, from the end of
 *                       initialisation to the last step (a C master's cost)
 *     --state-at K      at step K, after reading the outputs: fmi2GetFMUstate, fmi2SerializedFMUstateSize,
 *                       fmi2SerializeFMUstate and fmi2DeSerializeFMUstate of those bytes into a second state;
 *                       the run goes on to the end, then fmi2SetFMUstate of the deserialised state rewinds
 *                       to step K and steps K..N are run again (REPLAY lines); then fmi2FreeFMUstate of
 *                       both states, and the serialised bytes with one byte flipped are offered to
 *                       fmi2DeSerializeFMUstate and, if it takes them, to fmi2SetFMUstate: one of them must
 *                       refuse them with fmi2Error or fmi2Discard
 *     --corrupt-byte I  the byte flipped (bitwise not) for --state-at: index I, or size + I when I < 0
 *                       (default size / 2)
 *
 * Built for Linux (cc host.c -ldl -lm) and for Windows (zig cc -target x86_64-windows-gnu host.c): there
 * the library is binaries/win64/ID.dll, loaded with LoadLibrary, and --libpython is not available.  Built
 * for aarch64 Linux, it loads binaries/aarch64-linux/ID.so (the FMI 3 platform name the native FMU uses).
 *
 * Output, on stdout:  "DATA t x0_point x0_held out..." per communication point (the last point has
 *                     x0_held = nan: no step follows), all as %.17g so every double reads back exactly;
 *                     "DISCARD k" when a --refuse-at step was refused; for --state-at: "STATE k size" when
 *                     the state was saved, "REPLAY ..." lines as the DATA ones for the steps run again,
 *                     "CORRUPT index function status" for the altered state (the function that refused
 *                     it, and how); "DONE" after fmi2FreeInstance (which follows fmi2Terminate unless the
 *                     altered state was refused with fmi2Error, after which FMI 2.0 allows only
 *                     fmi2FreeInstance of the calls left).
 * On stderr:          "LOG status=S category=C instance=I: MESSAGE" for every logged message, where
 *                     MESSAGE is formatted the way FMI 2.0 asks of a host: vsnprintf over the format
 *                     string and its arguments, then "##" read back as "#" (newlines shown as "\n").
 * Exit status: 0 success, 2 usage or load error (dlopen, dlsym), 3 an FMI call returned fmi2Error or
 *              fmi2Fatal (the instance is then abandoned, never freed, as FMI requires after fatal; an
 *              altered state refused with fmi2Fatal too), 4 an unexpected status (also an altered state
 *              taken with fmi2OK or fmi2Warning).
 */
#ifndef _WIN32
#define _POSIX_C_SOURCE 200809L
#endif
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _WIN32
#include <windows.h>
#define PLATFORM_LIBRARY "win64/%s.dll"
#define RTLD_NOW 0
#define RTLD_LOCAL 0
#define RTLD_GLOBAL 0
static void *dlopen(const char *path, int flags)
{
    (void)flags;
    return (void *)LoadLibraryA(path);
}
static void *dlsym(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
static const char *dlerror(void)
{
    static char text[64];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
static double seconds(void)
{
    LARGE_INTEGER now, frequency;
    QueryPerformanceCounter(&now);
    QueryPerformanceFrequency(&frequency);
    return (double)now.QuadPart / (double)frequency.QuadPart;
}
#else
#include <dlfcn.h>
#ifdef __aarch64__
#define PLATFORM_LIBRARY "aarch64-linux/%s.so"
#else
#define PLATFORM_LIBRARY "linux64/%s.so"
#endif
static double seconds(void)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)now.tv_sec + 1e-9 * (double)now.tv_nsec;
}
#endif

/* --- the few FMI 2.0 declarations needed (fmi2FunctionTypes.h, fmi2TypesPlatform.h) ---------------- */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef char fmi2Byte;
typedef void *fmi2FMUstate;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
#define fmi2True 1
#define fmi2False 0

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*fmi2InstantiateTYPE)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                             const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*fmi2FreeInstanceTYPE)(fmi2Component);
typedef fmi2Status (*fmi2SetupExperimentTYPE)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*fmi2ComponentTYPE)(fmi2Component);
typedef fmi2Status (*fmi2SetRealTYPE)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef fmi2Status (*fmi2GetRealTYPE)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*fmi2SetIntegerTYPE)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Integer *);
typedef fmi2Status (*fmi2DoStepTYPE)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*fmi2GetFMUstateTYPE)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*fmi2SetFMUstateTYPE)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*fmi2FreeFMUstateTYPE)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*fmi2SerializedFMUstateSizeTYPE)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*fmi2SerializeFMUstateTYPE)(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t);
typedef fmi2Status (*fmi2DeSerializeFMUstateTYPE)(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);

#define MAX_OUT 64
#define MAX_SET 64
#define MAX_REFUSED 16

static const char *status_name(fmi2Status s)
{
    static const char *names[] = {"ok", "warning", "discard", "error", "fatal", "pending"};
    return (s >= fmi2OK && s <= fmi2Pending) ? names[s] : "invalid";
}

/* FMI 2.0 logger: the message is a printf format string; '#' is FMI's escape character ("##" = '#'). */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    char formatted[8192], shown[16384];
    size_t i, j = 0;
    va_list args;
    (void)env;
    va_start(args, message);
    vsnprintf(formatted, sizeof formatted, message ? message : "", args);
    va_end(args);
    for (i = 0; formatted[i] != '\0' && j + 2 < sizeof shown; i++) {
        if (formatted[i] == '#' && formatted[i + 1] == '#') {
            shown[j++] = '#';
            i++;
        } else if (formatted[i] == '\n') {
            shown[j++] = '\\';
            shown[j++] = 'n';
        } else {
            shown[j++] = formatted[i];
        }
    }
    shown[j] = '\0';
    fprintf(stderr, "LOG status=%s category=%s instance=%s: %s\n", status_name(status),
            category ? category : "", instance ? instance : "", shown);
    fflush(stderr);
}

static void *symbol(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (f == NULL) {
        fprintf(stderr, "host: dlsym(%s) failed: %s\n", name, dlerror());
        exit(2);
    }
    return f;
}

static int parse_assignment(const char *text, fmi2ValueReference *vr, double *value)
{
    char *end;
    unsigned long r = strtoul(text, &end, 10);
    if (*end != '=' || r > UINT_MAX)
        return 0;
    *vr = (fmi2ValueReference)r;
    *value = strtod(end + 1, &end);
    return *end == '\0';
}

/* Carries on when s is fmi2OK; abandons the run (exit 3, instance not freed) on error or fatal. */
static void check(fmi2Status s, const char *what)
{
    if (s == fmi2OK)
        return;
    fprintf(stdout, "STATUS %s %s\n", what, status_name(s));
    fflush(stdout);
    exit((s == fmi2Error || s == fmi2Fatal) ? 3 : 4);
}

/* The instance, the functions the stepping needs and the run's settings. */
typedef struct {
    fmi2Component c;
    fmi2SetRealTYPE set_real;
    fmi2GetRealTYPE get_real;
    fmi2DoStepTYPE do_step;
    fmi2ValueReference x0_vr, out_vr[MAX_OUT];
    int n_out, n_refused, timing;
    long refuse_at[MAX_REFUSED], n_steps;
    double step, amplitude, frequency;
} Run;

/* The FMU-state functions and the states of --state-at: the one saved, the one deserialised from its bytes. */
typedef struct {
    fmi2GetFMUstateTYPE get;
    fmi2SetFMUstateTYPE set;
    fmi2FreeFMUstateTYPE free_state;
    fmi2SerializedFMUstateSizeTYPE size_of;
    fmi2SerializeFMUstateTYPE serialize;
    fmi2DeSerializeFMUstateTYPE deserialize;
    long at;
    fmi2FMUstate saved, restored;
    fmi2Byte *bytes;
    size_t size;
} States;

/* Saves the state, serialises it and deserialises the bytes into a second state. */
static void save_state(fmi2Component c, States *s, long k)
{
    check(s->get(c, &s->saved), "fmi2GetFMUstate");
    check(s->size_of(c, s->saved, &s->size), "fmi2SerializedFMUstateSize");
    s->bytes = malloc(s->size > 0 ? s->size : 1);
    if (s->bytes == NULL) {
        fprintf(stderr, "host: out of memory for a state of %lu bytes\n", (unsigned long)s->size);
        exit(2);
    }
    check(s->serialize(c, s->saved, s->bytes, s->size), "fmi2SerializeFMUstate");
    check(s->deserialize(c, s->bytes, s->size, &s->restored), "fmi2DeSerializeFMUstate");
    printf("STATE %ld %lu\n", k, (unsigned long)s->size);
}

/* Offers the serialised bytes with one byte flipped to fmi2DeSerializeFMUstate and, if that takes them (an FMU
   may check a state only when it is set), to fmi2SetFMUstate; returns the refusal, fmi2Error or fmi2Discard.
   The altered state, if one was made, is freed after fmi2Discard; after fmi2Error only fmi2FreeInstance
   follows, which FMI 2.0 allows in the error state.  Exit 3 after fmi2Fatal (the instance abandoned, as
   after any fatal), exit 4 when neither function refuses. */
static fmi2Status offer_altered_state(fmi2Component c, States *s, int have_index, long index)
{
    fmi2FMUstate altered = NULL;
    fmi2Status status;
    const char *function = "fmi2DeSerializeFMUstate";
    size_t i;
    if (!have_index)
        i = s->size / 2;
    else if (index < 0 ? (size_t)(-index) <= s->size : (size_t)index < s->size)
        i = index < 0 ? s->size - (size_t)(-index) : (size_t)index;
    else {
        fprintf(stderr, "host: --corrupt-byte %ld is outside the state of %lu bytes\n", index, (unsigned long)s->size);
        exit(2);
    }
    s->bytes[i] = (fmi2Byte)~s->bytes[i];
    status = s->deserialize(c, s->bytes, s->size, &altered);
    if (status == fmi2OK || status == fmi2Warning) {
        function = "fmi2SetFMUstate";
        status = s->set(c, altered);
    }
    printf("CORRUPT %lu %s %s\n", (unsigned long)i, function, status_name(status));
    fflush(stdout);
    if (status == fmi2Fatal)
        exit(3);
    if (status != fmi2Error && status != fmi2Discard)
        exit(4);
    if (altered != NULL && status == fmi2Discard)
        check(s->free_state(c, &altered), "fmi2FreeFMUstate");
    return status;
}

/* Communication points first..n_steps, printed as tag lines.  The first pass (states given, NULL for a
   replay) tries the --refuse-at steps and saves states at states->at when that is set (>= 0). */
static void run_steps(const Run *r, long first, const char *tag, States *states)
{
    const double pi = 3.14159265358979323846;
    double out[MAX_OUT];
    long k;
    int i;
    for (k = first; k <= r->n_steps; k++) {
        double t = (double)k * r->step;
        double x0_point = r->amplitude * sin(2.0 * pi * r->frequency * t);
        double x0_held = r->amplitude * sin(2.0 * pi * r->frequency * (t + 0.5 * r->step));
        check(r->set_real(r->c, &r->x0_vr, 1, &x0_point), "fmi2SetReal");
        check(r->get_real(r->c, r->out_vr, (size_t)r->n_out, out), "fmi2GetReal");
        if (!r->timing || k == r->n_steps) {
            printf("%s %.17g %.17g %.17g", tag, t, x0_point, k < r->n_steps ? x0_held : NAN);
            for (i = 0; i < r->n_out; i++)
                printf(" %.17g", out[i]);
            printf("\n");
        }
        if (states != NULL && states->at >= 0 && k == states->at)
            save_state(r->c, states, k);
        if (k == r->n_steps)
            break;
        for (i = 0; states != NULL && i < r->n_refused; i++) {
            if (r->refuse_at[i] == k) {
                double bad = 1e4;
                fmi2Status s;
                check(r->set_real(r->c, &r->x0_vr, 1, &bad), "fmi2SetReal");
                s = r->do_step(r->c, t, r->step, fmi2True);
                if (s != fmi2Discard) {
                    printf("STATUS fmi2DoStep(out-of-range input) %s\n", status_name(s));
                    exit(4);
                }
                printf("DISCARD %ld\n", k);
            }
        }
        check(r->set_real(r->c, &r->x0_vr, 1, &x0_held), "fmi2SetReal");
        check(r->do_step(r->c, t, r->step, fmi2True), "fmi2DoStep");
    }
}

int main(int argc, char **argv)
{
    char path[4096], uri[4096];
    fmi2ValueReference real_vr[MAX_SET], int_vr[MAX_SET];
    double real_value[MAX_SET], int_value[MAX_SET];
    int n_real = 0, n_int = 0, logging_on = fmi2True, i, have_corrupt_index = 0;
    long corrupt_index = 0;
    char *list, *token;
    const char *libpython = NULL, *resources_uri = NULL, *model_identifier = "SAFOIBSuspension";
    double started = 0.0;
    clock_t started_cpu = 0;
    fmi2Status refusal = fmi2OK;
    Run run = {0};
    States states = {0};

    states.at = -1;
    if (argc < 10) {
        fprintf(stderr, "usage: %s UNZIP_DIR GUID INSTANCE_NAME STEP N_STEPS AMPLITUDE FREQUENCY X0_VR OUT_VRS "
                        "[--real VR=V] [--int VR=V] [--refuse-at K] [--no-logging] [--resources-uri URI] "
                        "[--libpython PATH] [--model-identifier ID] [--timing] [--state-at K [--corrupt-byte I]]\n",
                argv[0]);
        return 2;
    }
    run.step = strtod(argv[4], NULL);
    run.n_steps = strtol(argv[5], NULL, 10);
    run.amplitude = strtod(argv[6], NULL);
    run.frequency = strtod(argv[7], NULL);
    run.x0_vr = (fmi2ValueReference)strtoul(argv[8], NULL, 10);
    list = argv[9];
    for (token = strtok(list, ","); token != NULL && run.n_out < MAX_OUT; token = strtok(NULL, ","))
        run.out_vr[run.n_out++] = (fmi2ValueReference)strtoul(token, NULL, 10);
    for (i = 10; i < argc; i++) {
        if (strcmp(argv[i], "--real") == 0 && i + 1 < argc && n_real < MAX_SET) {
            if (!parse_assignment(argv[++i], &real_vr[n_real], &real_value[n_real])) {
                fprintf(stderr, "host: bad --real %s\n", argv[i]);
                return 2;
            }
            n_real++;
        } else if (strcmp(argv[i], "--int") == 0 && i + 1 < argc && n_int < MAX_SET) {
            if (!parse_assignment(argv[++i], &int_vr[n_int], &int_value[n_int])) {
                fprintf(stderr, "host: bad --int %s\n", argv[i]);
                return 2;
            }
            n_int++;
        } else if (strcmp(argv[i], "--refuse-at") == 0 && i + 1 < argc && run.n_refused < MAX_REFUSED) {
            run.refuse_at[run.n_refused++] = strtol(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--no-logging") == 0) {
            logging_on = fmi2False;
        } else if (strcmp(argv[i], "--resources-uri") == 0 && i + 1 < argc) {
            resources_uri = argv[++i];
        } else if (strcmp(argv[i], "--libpython") == 0 && i + 1 < argc) {
            libpython = argv[++i];
        } else if (strcmp(argv[i], "--model-identifier") == 0 && i + 1 < argc) {
            model_identifier = argv[++i];
        } else if (strcmp(argv[i], "--timing") == 0) {
            run.timing = 1;
        } else if (strcmp(argv[i], "--state-at") == 0 && i + 1 < argc) {
            states.at = strtol(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--corrupt-byte") == 0 && i + 1 < argc) {
            corrupt_index = strtol(argv[++i], NULL, 10);
            have_corrupt_index = 1;
        } else {
            fprintf(stderr, "host: unknown or incomplete option %s\n", argv[i]);
            return 2;
        }
    }
    if (states.at != -1 && (states.at < 0 || states.at > run.n_steps || run.timing)) {
        fprintf(stderr, "host: --state-at %ld needs 0 <= K <= N_STEPS = %ld and no --timing\n", states.at,
                run.n_steps);
        return 2;
    }
    if (have_corrupt_index && states.at < 0) {
        fprintf(stderr, "host: --corrupt-byte needs --state-at\n");
        return 2;
    }

    if (libpython != NULL && dlopen(libpython, RTLD_NOW | RTLD_GLOBAL) == NULL) {
        fprintf(stderr, "host: dlopen of libpython failed: %s\n", dlerror());
        return 2;
    }
    snprintf(path, sizeof path, "%s/binaries/" PLATFORM_LIBRARY, argv[1], model_identifier);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (lib == NULL) {
        fprintf(stderr, "host: dlopen failed: %s\n", dlerror());
        return 2;
    }
    fmi2InstantiateTYPE instantiate = (fmi2InstantiateTYPE)symbol(lib, "fmi2Instantiate");
    fmi2FreeInstanceTYPE free_instance = (fmi2FreeInstanceTYPE)symbol(lib, "fmi2FreeInstance");
    fmi2SetupExperimentTYPE setup = (fmi2SetupExperimentTYPE)symbol(lib, "fmi2SetupExperiment");
    fmi2ComponentTYPE enter_init = (fmi2ComponentTYPE)symbol(lib, "fmi2EnterInitializationMode");
    fmi2ComponentTYPE exit_init = (fmi2ComponentTYPE)symbol(lib, "fmi2ExitInitializationMode");
    fmi2ComponentTYPE terminate = (fmi2ComponentTYPE)symbol(lib, "fmi2Terminate");
    fmi2SetIntegerTYPE set_integer = (fmi2SetIntegerTYPE)symbol(lib, "fmi2SetInteger");
    run.set_real = (fmi2SetRealTYPE)symbol(lib, "fmi2SetReal");
    run.get_real = (fmi2GetRealTYPE)symbol(lib, "fmi2GetReal");
    run.do_step = (fmi2DoStepTYPE)symbol(lib, "fmi2DoStep");
    if (states.at >= 0) {
        states.get = (fmi2GetFMUstateTYPE)symbol(lib, "fmi2GetFMUstate");
        states.set = (fmi2SetFMUstateTYPE)symbol(lib, "fmi2SetFMUstate");
        states.free_state = (fmi2FreeFMUstateTYPE)symbol(lib, "fmi2FreeFMUstate");
        states.size_of = (fmi2SerializedFMUstateSizeTYPE)symbol(lib, "fmi2SerializedFMUstateSize");
        states.serialize = (fmi2SerializeFMUstateTYPE)symbol(lib, "fmi2SerializeFMUstate");
        states.deserialize = (fmi2DeSerializeFMUstateTYPE)symbol(lib, "fmi2DeSerializeFMUstate");
    }

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    if (resources_uri != NULL)
        snprintf(uri, sizeof uri, "%s", resources_uri);
    else
        snprintf(uri, sizeof uri, "file://%s/resources", argv[1]);
    run.c = instantiate(argv[3], fmi2CoSimulation, argv[2], uri, &callbacks, fmi2False, logging_on);
    if (run.c == NULL) {
        fprintf(stdout, "STATUS fmi2Instantiate null\n");
        return 3;
    }
    check(setup(run.c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    check(enter_init(run.c), "fmi2EnterInitializationMode");
    for (i = 0; i < n_real; i++)
        check(run.set_real(run.c, &real_vr[i], 1, &real_value[i]), "fmi2SetReal");
    for (i = 0; i < n_int; i++) {
        fmi2Integer v = (fmi2Integer)int_value[i];
        check(set_integer(run.c, &int_vr[i], 1, &v), "fmi2SetInteger");
    }
    check(exit_init(run.c), "fmi2ExitInitializationMode");

    started = seconds();
    started_cpu = clock();
    run_steps(&run, 0, "DATA", &states);
    if (run.timing)
        printf("ELAPSED %.9g %.9g\n", seconds() - started, (double)(clock() - started_cpu) / CLOCKS_PER_SEC);
    if (states.at >= 0) {
        check(states.set(run.c, states.restored), "fmi2SetFMUstate");
        run_steps(&run, states.at, "REPLAY", NULL);
        check(states.free_state(run.c, &states.saved), "fmi2FreeFMUstate");
        check(states.free_state(run.c, &states.restored), "fmi2FreeFMUstate");
        refusal = offer_altered_state(run.c, &states, have_corrupt_index, corrupt_index);
        free(states.bytes);
    }
    if (refusal != fmi2Error)
        check(terminate(run.c), "fmi2Terminate");
    free_instance(run.c);
    printf("DONE\n");
    fflush(stdout);
    return 0;
}
