/*
 * FMI 2.0 co-simulation glue of the native ISO 8608 road FMU (no Python inside): the road core
 * (fmu_src/road_core/) behind the same variables and timing as the pythonfmu road FMU
 * (fmu_src/road/iso8608_road.py, whose module docstring explains them), with the choices as Integer codes.
 *
 * The road is realised on the half grid j step/2.  At communication point t_k = k step the outputs are
 * x0 = x0(t_k + step/2) (the value to hold over the coming step) and x0_point = x0(t_k).  Every doStep
 * must be the parameter step long, except a step ending (within 1e-9 relative) on the grid point the road
 * is at already, which leaves the road there (a master's clipped last step).  A measured profile (the
 * parameter road = 1, the file resources/profile.csv) ends: a step past its end is refused, x0 at its last
 * point is NaN.
 *
 * Value references, names and start values come from road_variables.h, generated with the
 * modelDescription.xml by fosusp_fmu/packaging/native_road_fmu.py.  Refusals are logged (category
 * logStatusError or logStatusDiscard), escaped for printf-style loggers (% as %%, # as ##).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_conventions.h"
#include "fmi2Functions.h"
#include "iso8608_grid.h"
#include "road_profile.h"
#include "road_variables.h"

#define MESSAGE_SIZE 1024
#define STEP_RTOL 1e-9
#define PROFILE_FILE "profile.csv"

typedef enum { MODE_INSTANTIATED, MODE_INITIALISATION, MODE_STEPPING, MODE_TERMINATED } Mode;

typedef struct {
    fmi2CallbackFunctions callbacks;
    char *name, *resources;         /* instance name; resources folder path (NULL: none given) */
    int logging;
    Mode mode;
    double reals[N_REALS];
    fmi2Integer integers[N_INTEGERS];
    double start_time;
    long long k;                    /* communication points passed */
    int ready;                      /* the source below is built from the current parameters */
    iso8608_grid_t grid;            /* road = random */
    road_profile_t profile;         /* road = profile */
    double half[2];                 /* x0 at half-grid 2k and 2k + 1 */
    double end;                     /* time the road ends [s] (INFINITY for the random road) */
} Road;

static void log_message(Road *r, fmi2Status status, const char *format, ...)
{
    char text[MESSAGE_SIZE], escaped[2 * MESSAGE_SIZE + 1];
    va_list args;
    if (r->callbacks.logger == NULL)
        return;
    va_start(args, format);
    vsnprintf(text, sizeof text, format, args);
    va_end(args);
    escape_log_message(text, escaped, sizeof escaped);
    r->callbacks.logger(r->callbacks.componentEnvironment, r->name, status,
                        status == fmi2Discard ? "logStatusDiscard" : "logStatusError", escaped);
}

/* --- the road of the parameters -------------------------------------------------------------------- */

static void release_source(Road *r)
{
    road_profile_free(&r->profile);
    r->ready = 0;
}

/* x0 at half-grid index j of a profile road (NaN past its end). */
static double profile_value(Road *r, long long j)
{
    return road_profile_elevation(&r->profile, r->reals[VR_SPEED], 0.5 * r->reals[VR_STEP] * (double)j);
}

/* Build the road from the parameters, positioned at k = 0; 0, or -1 with the reason in error. */
static int build_source(Road *r, char *error, int size)
{
    double step = r->reals[VR_STEP], speed = r->reals[VR_SPEED];
    fmi2Integer road = r->integers[VR_ROAD], seed = r->integers[VR_SEED];
    release_source(r);
    if (!(isfinite(step) && step > 0.0)) {
        snprintf(error, (size_t)size, "step = %.17g is not allowed; the communication step must be a finite number "
                 "> 0 [s]", step);
        return -1;
    }
    if (road != ROAD_RANDOM && road != ROAD_PROFILE) {
        snprintf(error, (size_t)size, "road = %d is not allowed; allowed: 0 (random), 1 (profile)", (int)road);
        return -1;
    }
    if (road == ROAD_PROFILE) {
        char path[4096];
        if (!(isfinite(speed) && speed > 0.0)) {
            snprintf(error, (size_t)size, "speed = %.17g is not allowed; the vehicle speed must be a finite number "
                     "> 0 [m/s]", speed);
            return -1;
        }
        snprintf(path, sizeof path, "%s/" PROFILE_FILE, r->resources ? r->resources : ".");
        FILE *probe = r->resources ? fopen(path, "rb") : NULL;
        if (probe == NULL) {
            snprintf(error, (size_t)size, "road = 1 (profile) is not allowed: this FMU packs no measured profile "
                     "(build it with build_scripts/build_road_fmu.py --profile CSV); allowed: 0 (random)");
            return -1;
        }
        fclose(probe);
        if (road_profile_read(&r->profile, path, error, size) != 0)
            return -1;
        r->end = road_profile_duration(&r->profile, speed);
        r->half[0] = profile_value(r, 0);
        r->half[1] = profile_value(r, 1);
    } else {
        if (seed < 0) {
            snprintf(error, (size_t)size, "seed = %d is not allowed; the seed must be an integer >= 0", (int)seed);
            return -1;
        }
        if (iso8608_grid_start(&r->grid, r->integers[VR_ROAD_CLASS], speed, r->integers[VR_CONVENTION],
                               (uint64_t)seed, r->integers[VR_START], 0.5 * step, error, size) != 0)
            return -1;
        r->end = INFINITY;
        r->half[0] = iso8608_grid_next(&r->grid);
        r->half[1] = iso8608_grid_next(&r->grid);
    }
    r->k = 0;
    r->ready = 1;
    return 0;
}

/* Move the road to the next communication point. */
static void advance(Road *r)
{
    r->k++;
    if (r->integers[VR_ROAD] == ROAD_PROFILE) {
        r->half[0] = profile_value(r, 2 * r->k);
        r->half[1] = profile_value(r, 2 * r->k + 1);
    } else {
        r->half[0] = iso8608_grid_next(&r->grid);
        r->half[1] = iso8608_grid_next(&r->grid);
    }
}

/* --- resources ------------------------------------------------------------------------------------- */

/* The local folder of the resource location (file_uri_path), without a trailing slash; NULL for anything else. */
static char *resources_folder(const char *uri)
{
    char *out = file_uri_path(uri);
    size_t j = out != NULL ? strlen(out) : 0;
    while (j > 1 && out[j - 1] == '/')
        out[--j] = '\0';
    return out;
}

/* --- life cycle ------------------------------------------------------------------------------------ */

static void set_defaults(Road *r)
{
    r->reals[VR_SPEED] = START_SPEED;
    r->reals[VR_STEP] = START_STEP;
    r->integers[VR_ROAD] = START_ROAD;
    r->integers[VR_ROAD_CLASS] = START_ROAD_CLASS;
    r->integers[VR_SEED] = START_SEED;
    r->integers[VR_CONVENTION] = START_CONVENTION;
    r->integers[VR_START] = START_START;
    r->start_time = 0.0;
    r->mode = MODE_INSTANTIATED;
    release_source(r);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    Road *r;
    (void)visible;
    if (functions == NULL || instanceName == NULL)
        return NULL;
    r = calloc(1, sizeof *r);
    if (r == NULL)
        return NULL;
    r->callbacks = *functions;
    r->logging = loggingOn;
    r->name = malloc(strlen(instanceName) + 1);
    if (r->name == NULL) {
        free(r);
        return NULL;
    }
    strcpy(r->name, instanceName);
    if (fmuType != fmi2CoSimulation) {
        log_message(r, fmi2Error, "fmi2Instantiate: this FMU supports co-simulation only (fmuType = %d)", (int)fmuType);
        free(r->name);
        free(r);
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, ROAD_GUID) != 0) {
        log_message(r, fmi2Error, "fmi2Instantiate: GUID %s is not this FMU's %s", fmuGUID ? fmuGUID : "(null)",
                    ROAD_GUID);
        free(r->name);
        free(r);
        return NULL;
    }
    r->resources = resources_folder(fmuResourceLocation);
    set_defaults(r);
    return r;
}

void fmi2FreeInstance(fmi2Component c)
{
    Road *r = c;
    if (r == NULL)
        return;
    release_source(r);
    free(r->resources);
    free(r->name);
    free(r);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n, const fmi2String categories[])
{
    (void)n;
    (void)categories;
    ((Road *)c)->logging = loggingOn;
    return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    ((Road *)c)->start_time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    ((Road *)c)->mode = MODE_INITIALISATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    Road *r = c;
    char error[MESSAGE_SIZE];
    if (r->mode != MODE_INITIALISATION) {
        log_message(r, fmi2Error, "fmi2ExitInitializationMode called outside initialisation mode");
        return fmi2Error;
    }
    if (build_source(r, error, sizeof error) != 0) {   /* the realisation starts afresh at the start time */
        log_message(r, fmi2Error, "parameter refused: %s", error);
        return fmi2Error;
    }
    r->mode = MODE_STEPPING;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    ((Road *)c)->mode = MODE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    set_defaults(c);
    return fmi2OK;
}

/* --- variables ------------------------------------------------------------------------------------- */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    Road *r = c;
    char error[MESSAGE_SIZE];
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= N_REALS) {
            log_message(r, fmi2Error, "fmi2GetReal: no Real variable has value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
        if (vr[i] == VR_X0 || vr[i] == VR_X0_POINT) {
            /* before initialisation the road of the parameters set so far (0 while they are refused) */
            if (!r->ready && build_source(r, error, sizeof error) != 0) {
                value[i] = 0.0;
                continue;
            }
            value[i] = r->half[vr[i] == VR_X0 ? 1 : 0];
        } else {
            value[i] = r->reals[vr[i]];
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    Road *r = c;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= N_INTEGERS) {
            log_message(r, fmi2Error, "fmi2GetInteger: no Integer variable has value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
        value[i] = r->integers[vr[i]];
    }
    return fmi2OK;
}

static fmi2Status refuse_fixed(Road *r, const char *function)
{
    log_message(r, fmi2Error, "%s: the parameters are fixed; they cannot be set after initialisation", function);
    return fmi2Error;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    Road *r = c;
    if (r->mode == MODE_STEPPING || r->mode == MODE_TERMINATED)
        return refuse_fixed(r, "fmi2SetReal");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_SPEED && vr[i] != VR_STEP) {
            log_message(r, fmi2Error, "fmi2SetReal: value reference %u is not a Real parameter (speed, step)",
                        (unsigned)vr[i]);
            return fmi2Error;
        }
        r->reals[vr[i]] = value[i];
    }
    release_source(r);
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    Road *r = c;
    if (r->mode == MODE_STEPPING || r->mode == MODE_TERMINATED)
        return refuse_fixed(r, "fmi2SetInteger");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= N_INTEGERS) {
            log_message(r, fmi2Error, "fmi2SetInteger: no Integer variable has value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
        r->integers[vr[i]] = value[i];
    }
    release_source(r);
    return fmi2OK;
}

static fmi2Status no_such_type(fmi2Component c, const char *function, size_t nvr)
{
    if (nvr == 0)
        return fmi2OK;
    log_message(c, fmi2Error, "%s: this FMU has no variable of that type", function);
    return fmi2Error;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2GetBoolean", nvr);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2GetString", nvr);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2SetBoolean", nvr);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    (void)vr;
    (void)value;
    return no_such_type(c, "fmi2SetString", nvr);
}

/* --- stepping -------------------------------------------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    Road *r = c;
    double step = r->reals[VR_STEP], now, clock;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (r->mode != MODE_STEPPING) {
        log_message(r, fmi2Discard, r->mode == MODE_TERMINATED
                    ? "doStep called after fmi2Terminate (only fmi2Reset or fmi2FreeInstance may follow)"
                    : "doStep called before initialisation finished (call exitInitializationMode first)");
        return fmi2Discard;
    }
    now = r->start_time + (double)r->k * step;
    clock = STEP_RTOL * fmax(step, fabs(now));
    if (communicationStepSize > 0.0 && fabs(currentCommunicationPoint - now) <= clock
        && fabs(currentCommunicationPoint + communicationStepSize - now) <= clock)
        return fmi2OK;   /* the master's clock catching up with the grid point the road is at */
    if (!(fabs(communicationStepSize - step) <= STEP_RTOL * step)) {
        log_message(r, fmi2Discard, "doStep with communication step %.17g s, but the road is realised on step = "
                    "%.17g s (set the parameter step to the master's communication step)", communicationStepSize, step);
        return fmi2Discard;
    }
    if (!(fabs(currentCommunicationPoint - now) <= clock)) {
        log_message(r, fmi2Discard, "doStep at current time %.17g s, but the road is at %.17g s",
                    currentCommunicationPoint, now);
        return fmi2Discard;
    }
    if ((double)(r->k + 1) * step > r->end * (1.0 + STEP_RTOL)) {
        log_message(r, fmi2Discard, "doStep from %.17g s by %.17g s leaves the measured profile, which ends at %.17g s "
                    "(its length over the speed)", currentCommunicationPoint, communicationStepSize, r->end);
        return fmi2Discard;
    }
    advance(r);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    log_message(c, fmi2Error, "fmi2CancelStep: doStep never returns fmi2Pending here");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s;
    (void)value;
    log_message(c, fmi2Discard, "fmi2GetStatus: no asynchronous step to report on");
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    Road *r = c;
    if (s == fmi2LastSuccessfulTime) {
        *value = r->start_time + (double)r->k * r->reals[VR_STEP];
        return fmi2OK;
    }
    return fmi2GetStatus(c, s, NULL);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)value;
    return fmi2GetStatus(c, s, NULL);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    (void)value;
    return fmi2GetStatus(c, s, NULL);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)value;
    return fmi2GetStatus(c, s, NULL);
}

/* --- what this FMU does not offer (canGetAndSetFMUstate, providesDirectionalDerivative and
   canInterpolateInputs are false in its description; it has no inputs) ------------------------------ */

static fmi2Status not_offered(fmi2Component c, const char *function)
{
    log_message(c, fmi2Error, "%s is not offered by this FMU (see its modelDescription.xml)", function);
    return fmi2Error;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return not_offered(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return not_offered(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return not_offered(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n)
{
    (void)s;
    (void)n;
    return not_offered(c, "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n)
{
    (void)s;
    (void)b;
    (void)n;
    return not_offered(c, "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s)
{
    (void)b;
    (void)n;
    (void)s;
    return not_offered(c, "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[])
{
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return not_offered(c, "fmi2GetDirectionalDerivative");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr; (void)nvr; (void)order; (void)value;
    return not_offered(c, "fmi2SetRealInputDerivatives");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)nvr; (void)order; (void)value;
    return not_offered(c, "fmi2GetRealOutputDerivatives");
}
