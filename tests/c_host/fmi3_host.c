/* A minimal FMI 3.0 co-simulation host in C for the tests: loads an FMU's binary with dlopen, instantiates it,
   sets parameters, runs a harmonic road with fixed communication steps and prints every point's outputs; with
   --state-at K it saves the FMU state after K steps, serialises and deserialises it, runs on to the end, sets the
   deserialised state and runs the steps after K again (printed as REPLAY), then frees both states.

   usage: fmi3_host LIBRARY TOKEN STEP N_STEPS AMPLITUDE FREQUENCY X0_VR OUTPUT_VRS [--real VR=VALUE]...
                    [--int VR=VALUE]... [--state-at K] [--no-logging]
   OUTPUT_VRS is a comma-separated list of Float64 value references.  Lines on stdout:
     DATA t x0_point x0_held output...   (x0_held: the value held over the step that starts at t)
     REPLAY ... (the same, after the rewind)   STATE <size>   DONE
   Messages of the FMU go to stderr as "LOG <status> <category> <message>".  Exit status 0 when every call
   returned fmi3OK, 1 otherwise (the failing call is named on stderr). */
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3FunctionTypes.h"

#define MAX_OUTPUTS 64
#define MAX_PARAMETERS 64

typedef struct {
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3FreeInstanceTYPE *free_instance;
    fmi3EnterInitializationModeTYPE *enter_initialization;
    fmi3ExitInitializationModeTYPE *exit_initialization;
    fmi3SetFloat64TYPE *set_float64;
    fmi3GetFloat64TYPE *get_float64;
    fmi3SetInt32TYPE *set_int32;
    fmi3DoStepTYPE *do_step;
    fmi3TerminateTYPE *terminate;
    fmi3GetFMUStateTYPE *get_state;
    fmi3SetFMUStateTYPE *set_state;
    fmi3FreeFMUStateTYPE *free_state;
    fmi3SerializedFMUStateSizeTYPE *state_size;
    fmi3SerializeFMUStateTYPE *serialize;
    fmi3DeserializeFMUStateTYPE *deserialize;
} Api;

static void log_message(fmi3InstanceEnvironment environment, fmi3Status status, fmi3String category,
                        fmi3String message)
{
    (void)environment;
    fprintf(stderr, "LOG %d %s %s\n", (int)status, category, message);
}

static void *symbol(void *library, const char *name)
{
    void *f = dlsym(library, name);
    if (f == NULL) {
        fprintf(stderr, "the library exports no %s\n", name);
        exit(1);
    }
    return f;
}

static void check(fmi3Status status, const char *call)
{
    if (status != fmi3OK) {
        fprintf(stderr, "%s returned status %d\n", call, (int)status);
        exit(1);
    }
}

typedef struct {
    const Api *api;
    fmi3Instance instance;
    double step, amplitude, frequency;
    fmi3ValueReference x0;
    fmi3ValueReference outputs[MAX_OUTPUTS];
    size_t n_outputs;
} Run;

static double road(const Run *run, double t)
{
    return run->amplitude * sin(2.0 * 3.14159265358979323846 * run->frequency * t);
}

/* steps first..last-1, printing each point from first to last under tag */
static void run_steps(const Run *run, int first, int last, const char *tag)
{
    int k;
    double values[MAX_OUTPUTS];
    for (k = first; k <= last; k++) {
        double t = k * run->step, point = road(run, t), held = road(run, t + 0.5 * run->step);
        fmi3Boolean event, terminate, early;
        fmi3Float64 reached;
        size_t i;
        check(run->api->set_float64(run->instance, &run->x0, 1, &point, 1), "fmi3SetFloat64");
        check(run->api->get_float64(run->instance, run->outputs, run->n_outputs, values, run->n_outputs),
              "fmi3GetFloat64");
        printf("%s %.17g %.17g %.17g", tag, t, point, held);
        for (i = 0; i < run->n_outputs; i++)
            printf(" %.17g", values[i]);
        printf("\n");
        if (k == last)
            break;
        check(run->api->set_float64(run->instance, &run->x0, 1, &held, 1), "fmi3SetFloat64");
        check(run->api->do_step(run->instance, t, run->step, fmi3False, &event, &terminate, &early, &reached),
              "fmi3DoStep");
        if (event || terminate || early || reached != t + run->step) {
            fprintf(stderr, "fmi3DoStep at %.17g: event %d terminate %d early %d reached %.17g\n", t, event,
                    terminate, early, reached);
            exit(1);
        }
    }
}

int main(int argc, char **argv)
{
    Api api;
    Run run;
    void *library;
    int n_steps, state_at = -1, logging = 1, a;
    char *list, *item;
    fmi3ValueReference real_vrs[MAX_PARAMETERS], int_vrs[MAX_PARAMETERS];
    fmi3Float64 reals[MAX_PARAMETERS];
    fmi3Int32 ints[MAX_PARAMETERS];
    size_t n_reals = 0, n_ints = 0;
    if (argc < 9) {
        fprintf(stderr, "usage: %s LIBRARY TOKEN STEP N_STEPS AMPLITUDE FREQUENCY X0_VR OUTPUT_VRS [options]\n",
                argv[0]);
        return 2;
    }
    memset(&run, 0, sizeof run);
    run.step = atof(argv[3]);
    n_steps = atoi(argv[4]);
    run.amplitude = atof(argv[5]);
    run.frequency = atof(argv[6]);
    run.x0 = (fmi3ValueReference)atoi(argv[7]);
    list = argv[8];
    for (item = strtok(list, ","); item != NULL && run.n_outputs < MAX_OUTPUTS; item = strtok(NULL, ","))
        run.outputs[run.n_outputs++] = (fmi3ValueReference)atoi(item);
    for (a = 9; a < argc; a++) {
        if (strcmp(argv[a], "--real") == 0 && a + 1 < argc && n_reals < MAX_PARAMETERS) {
            real_vrs[n_reals] = (fmi3ValueReference)atoi(argv[++a]);
            reals[n_reals++] = atof(strchr(argv[a], '=') + 1);
        } else if (strcmp(argv[a], "--int") == 0 && a + 1 < argc && n_ints < MAX_PARAMETERS) {
            int_vrs[n_ints] = (fmi3ValueReference)atoi(argv[++a]);
            ints[n_ints++] = atoi(strchr(argv[a], '=') + 1);
        } else if (strcmp(argv[a], "--state-at") == 0 && a + 1 < argc) {
            state_at = atoi(argv[++a]);
        } else if (strcmp(argv[a], "--no-logging") == 0) {
            logging = 0;
        } else {
            fprintf(stderr, "unknown option %s\n", argv[a]);
            return 2;
        }
    }
    library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (library == NULL) {
        fprintf(stderr, "cannot load %s: %s\n", argv[1], dlerror());
        return 1;
    }
    api.instantiate = (fmi3InstantiateCoSimulationTYPE *)symbol(library, "fmi3InstantiateCoSimulation");
    api.free_instance = (fmi3FreeInstanceTYPE *)symbol(library, "fmi3FreeInstance");
    api.enter_initialization = (fmi3EnterInitializationModeTYPE *)symbol(library, "fmi3EnterInitializationMode");
    api.exit_initialization = (fmi3ExitInitializationModeTYPE *)symbol(library, "fmi3ExitInitializationMode");
    api.set_float64 = (fmi3SetFloat64TYPE *)symbol(library, "fmi3SetFloat64");
    api.get_float64 = (fmi3GetFloat64TYPE *)symbol(library, "fmi3GetFloat64");
    api.set_int32 = (fmi3SetInt32TYPE *)symbol(library, "fmi3SetInt32");
    api.do_step = (fmi3DoStepTYPE *)symbol(library, "fmi3DoStep");
    api.terminate = (fmi3TerminateTYPE *)symbol(library, "fmi3Terminate");
    api.get_state = (fmi3GetFMUStateTYPE *)symbol(library, "fmi3GetFMUState");
    api.set_state = (fmi3SetFMUStateTYPE *)symbol(library, "fmi3SetFMUState");
    api.free_state = (fmi3FreeFMUStateTYPE *)symbol(library, "fmi3FreeFMUState");
    api.state_size = (fmi3SerializedFMUStateSizeTYPE *)symbol(library, "fmi3SerializedFMUStateSize");
    api.serialize = (fmi3SerializeFMUStateTYPE *)symbol(library, "fmi3SerializeFMUState");
    api.deserialize = (fmi3DeserializeFMUStateTYPE *)symbol(library, "fmi3DeserializeFMUState");
    run.api = &api;
    run.instance = api.instantiate("car", argv[2], NULL, fmi3False, logging ? fmi3True : fmi3False, fmi3False,
                                   fmi3False, NULL, 0, NULL, log_message, NULL);
    if (run.instance == NULL) {
        fprintf(stderr, "fmi3InstantiateCoSimulation returned NULL\n");
        return 1;
    }
    check(api.enter_initialization(run.instance, fmi3False, 0.0, 0.0, fmi3False, 0.0), "fmi3EnterInitializationMode");
    check(api.set_float64(run.instance, real_vrs, n_reals, reals, n_reals), "fmi3SetFloat64 (parameters)");
    check(api.set_int32(run.instance, int_vrs, n_ints, ints, n_ints), "fmi3SetInt32 (parameters)");
    check(api.exit_initialization(run.instance), "fmi3ExitInitializationMode");
    if (state_at < 0 || state_at >= n_steps) {
        run_steps(&run, 0, n_steps, "DATA");
    } else {
        fmi3FMUState saved = NULL, copy = NULL;
        size_t size = 0;
        fmi3Byte *bytes;
        run_steps(&run, 0, state_at, "DATA");
        check(api.get_state(run.instance, &saved), "fmi3GetFMUState");
        check(api.state_size(run.instance, saved, &size), "fmi3SerializedFMUStateSize");
        bytes = malloc(size);
        if (bytes == NULL)
            return 1;
        check(api.serialize(run.instance, saved, bytes, size), "fmi3SerializeFMUState");
        check(api.deserialize(run.instance, bytes, size, &copy), "fmi3DeserializeFMUState");
        printf("STATE %lu\n", (unsigned long)size);
        free(bytes);
        /* the state functions left the run as it was: go on from the point after state_at */
        run_steps(&run, state_at, n_steps, "CONTINUE");
        check(api.set_state(run.instance, copy), "fmi3SetFMUState");
        run_steps(&run, state_at, n_steps, "REPLAY");
        check(api.free_state(run.instance, &saved), "fmi3FreeFMUState");
        check(api.free_state(run.instance, &copy), "fmi3FreeFMUState");
    }
    check(api.terminate(run.instance), "fmi3Terminate");
    api.free_instance(run.instance);
    dlclose(library);
    printf("DONE\n");
    return 0;
}
