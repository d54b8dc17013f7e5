/* The SA-FOIB quarter-car model core (model.h): the variable tables, parameter validation, the model's
   records and their memory, step planning, outputs and the serialised state.  The time stepping itself
   is in kernel.c, the fast memory's kernel construction in soe.c. */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kernel.h"
#include "model.h"

#ifndef FOSUSP_SOURCE_DIGEST
#error "compile with -DFOSUSP_SOURCE_DIGEST=\"<SHA-256 of the core's sources>\"" (the loader checks it)
#endif

#define MODEL_VERSION "0.3.0"
#define STATE_FORMAT 2u

/* digest of the sources this library was compiled from (safoib_core.kernel refuses any other) */
FOSUSP_API const char *fosusp_source_digest(void) { return FOSUSP_SOURCE_DIGEST; }
FOSUSP_API const char *fosusp_version(void) { return MODEL_VERSION; }

/* --- the tables ---------------------------------------------------------------------------------- */

enum { P_M1, P_M2, P_K1, P_KT, P_C, P_MU, P_LAMBDA_MAX, P_LAMBDA_MIN, P_CONTROL, P_VALVE_TIME_CONSTANT,
       P_INTERNAL_STEP, P_FRACTIONAL_MEMORY, P_MEMORY_TOLERANCE, P_MEMORY_HORIZON, PARAMETER_COUNT };

/* the fast memory's exponentials cover distances from internal_step / MEMORY_RANGE_DIVISOR on; the
   intervals younger than that are integrated exactly, so shorter substeps need no smaller range */
#define MEMORY_RANGE_DIVISOR 64.0
/* largest |x0| [m] accepted as road input; beyond it the tyre force overflows long before physics ends */
#define MAX_ROAD_INPUT 1e3
/* most substeps one communication step may take */
#define MAX_SUBSTEPS 10000000LL

/* A Real parameter's allowed text is its range written out ("low <= name <= high (finite)", the bounds
   as %.10g writes them); the tests check each against its bounds. */
#define REAL(name, unit, text, start, low, high, low_open, allowed) \
    { name, unit, text, FOSUSP_REAL, start, low, high, low_open, 0, allowed, NULL }
#define CHOICE(name, text, start, high, choices) \
    { name, "", text, FOSUSP_INTEGER, start, 0.0, high, 0, 0, choices, choices }

static const FosuspParameter parameters[PARAMETER_COUNT] = {
    REAL("m1", "kg", "sprung (body) mass", 320.0, 1e-3, 1e6, 0, "0.001 <= m1 <= 1000000 (finite)"),
    REAL("m2", "kg", "unsprung (wheel) mass", 45.0, 1e-3, 1e6, 0, "0.001 <= m2 <= 1000000 (finite)"),
    REAL("k1", "N/m", "suspension spring stiffness", 22000.0, 0.0, 1e9, 0, "0 <= k1 <= 1000000000 (finite)"),
    REAL("kt", "N/m", "tyre stiffness", 190000.0, 0.0, 1e9, 1, "0 < kt <= 1000000000 (finite)"),
    REAL("c", "N.s/m", "suspension damping coefficient", 1500.0, 0.0, 1e7, 0, "0 <= c <= 10000000 (finite)"),
    /* 1 < mu <= 2; within 1e-6 of 1 the kernel of order mu - 1 cannot be represented to tolerance */
    REAL("mu", "1", "Caputo order of the fractional inerter (2 = ordinary inerter)", 1.7, 1.0 + 1e-6, 2.0, 0,
         "1.000001 <= mu <= 2 (finite)"),
    REAL("lambda_max", "1", "large inertance-to-sprung-mass ratio, b_max = lambda_max m1", 0.1, 0.0, 10.0, 0,
         "0 <= lambda_max <= 10 (finite)"),
    REAL("lambda_min", "1", "small inertance-to-sprung-mass ratio, b_min = lambda_min m1", 0.0, 0.0, 10.0, 0,
         "0 <= lambda_min <= 10 (finite)"),
    CHOICE("control", "1 = acceleration-velocity switch (AVS), 0 = passive (b = b_max)", 1, 1,
           "0 (passive) or 1 (AVS)"),
    REAL("valve_time_constant", "s", "time constant of the valve: the inertance follows the AVS command as a "
         "first-order lag (0 = ideal switch; real valves 0.005-0.02 s)", 0.0, 0.0, 10.0, 0,
         "0 <= valve_time_constant <= 10 (finite)"),
    REAL("internal_step", "s", "largest internal integration step; each communication step is cut into equal "
         "substeps no longer than this", 5e-4, 1e-6, 0.01, 0, "1e-06 <= internal_step <= 0.01 (finite)"),
    CHOICE("fractional_memory", "0 = fast sum-of-exponentials memory, 1 = exact full history", 0, 1,
           "0 (fast) or 1 (exact)"),
    REAL("memory_tolerance", "1", "relative accuracy of the fast memory (its exponentials cover the past from "
         "internal_step/64 to memory_horizon ago; younger intervals are integrated exactly)", 1e-10, 1e-14, 1e-3, 0,
         "1e-14 <= memory_tolerance <= 0.001 (finite)"),
    REAL("memory_horizon", "s", "longest past the fast memory represents to memory_tolerance; older history "
         "fades slowly", 3600.0, 1.0, 1e7, 0, "1 <= memory_horizon <= 10000000 (finite)"),
};

enum { O_INERTANCE_STATE = 12, OUTPUT_COUNT = 15, REAL_OUTPUT_COUNT = 12 };

static const FosuspOutput outputs[OUTPUT_COUNT] = {
    {"body_acceleration", "m/s2", "sprung-mass acceleration x1'' (a change of x0 acts through the inerter's "
     "implicit weight; fully at mu = 2)", FOSUSP_REAL, 0, 1},
    {"suspension_deflection", "m", "suspension dynamic deflection x1 - x2", FOSUSP_REAL, 0, 0},
    {"wheel_dynamic_load", "N", "wheel dynamic load kt (x2 - x0), from the input as last set", FOSUSP_REAL, 0, 1},
    {"x1", "m", "body displacement from static equilibrium", FOSUSP_REAL, 0, 0},
    {"x2", "m", "wheel displacement from static equilibrium", FOSUSP_REAL, 0, 0},
    {"v1", "m/s", "body velocity", FOSUSP_REAL, 0, 0},
    {"v2", "m/s", "wheel velocity", FOSUSP_REAL, 0, 0},
    {"relative_velocity", "m/s", "relative velocity vr = v1 - v2", FOSUSP_REAL, 0, 0},
    {"relative_acceleration", "m/s2", "relative acceleration ar = x1'' - x2''", FOSUSP_REAL, 0, 1},
    {"inerter_force", "N", "inerter force F = b D^mu xr", FOSUSP_REAL, 0, 1},
    {"inertance", "kg", "inertance b the valve currently provides, always in [b_min, b_max] (the equivalent "
     "inertance while sliding)", FOSUSP_REAL, 0, 0},
    {"inertance_command", "kg", "inertance the valve is told to provide: b_max, b_min, or the equivalent "
     "inertance while sliding (equal to inertance for the ideal valve; with valve_time_constant > 0 the command "
     "inertance follows)", FOSUSP_REAL, 0, 0},
    {"inertance_state", "", "1 while the valve is commanded to b_max, 0 otherwise (b_min or sliding)",
     FOSUSP_INTEGER, 1, 0},
    {"valve_sliding", "", "1 while the AVS law is in its sliding regime (equivalent inertance between b_min and "
     "b_max)", FOSUSP_INTEGER, 1, 0},
    {"switch_count", "", "number of valve events since the start: a switch between b_max and b_min, or "
     "entering the sliding regime", FOSUSP_INTEGER, 1, 0},
};

/* snprintf of a number with '.' as decimal point whatever the host's locale */
static void format_number(char *out, size_t size, const char *format, int precision, double value)
{
    snprintf(out, size, format, precision, value);
    for (char *c = out; *c; c++)
        if (*c == ',')
            *c = '.';
}

/* value as Python's repr writes a float: the shortest digits that read back, fixed notation for decimal
   exponents -4..15 (with ".0" for whole numbers), otherwise d.ddde+XX; Integer-valued choices as integers */
static void repr(double value, char *out, size_t size)
{
    if (isnan(value)) {
        snprintf(out, size, "nan");
        return;
    }
    if (isinf(value)) {
        snprintf(out, size, value > 0 ? "inf" : "-inf");
        return;
    }
    char scientific[40];
    for (int p = 1; p <= 17; p++) {
        snprintf(scientific, sizeof scientific, "%.*e", p - 1, value);
        if (strtod(scientific, NULL) == value)
            break;
    }
    /* split "-d.ddde+XX" into sign, digits and exponent */
    const char *c = scientific;
    int negative = *c == '-';
    if (negative)
        c++;
    char digits[20];
    int n = 0;
    for (; *c && *c != 'e'; c++)
        if (*c >= '0' && *c <= '9')
            digits[n++] = *c;
    digits[n] = '\0';
    int exponent = atoi(c + 1);
    char body[40];
    if (exponent >= -4 && exponent < 16) {
        char *b = body;
        if (exponent < 0) {
            b += sprintf(b, "0.");
            for (int k = 0; k < -exponent - 1; k++)
                *b++ = '0';
            b += sprintf(b, "%s", digits);
        } else {
            for (int k = 0; k <= exponent; k++)
                *b++ = k < n ? digits[k] : '0';
            *b++ = '.';
            if (n > exponent + 1)
                b += sprintf(b, "%s", digits + exponent + 1);
            else
                *b++ = '0';
        }
        *b = '\0';
    } else {
        snprintf(body, sizeof body, "%c%s%se%c%02d", digits[0], n > 1 ? "." : "", n > 1 ? digits + 1 : "",
                 exponent < 0 ? '-' : '+', abs(exponent));
    }
    snprintf(out, size, "%s%s", negative ? "-" : "", body);
}

static void say(char *message, size_t size, const char *format, ...)
{
    if (message == NULL || size == 0)
        return;
    va_list args;
    va_start(args, format);
    vsnprintf(message, size, format, args);
    va_end(args);
}

FOSUSP_API int fosusp_parameter_count(void) { return PARAMETER_COUNT; }
FOSUSP_API double fosusp_max_road_input(void) { return MAX_ROAD_INPUT; }
FOSUSP_API int fosusp_output_count(void) { return OUTPUT_COUNT; }
FOSUSP_API int fosusp_real_output_count(void) { return REAL_OUTPUT_COUNT; }

FOSUSP_API const FosuspParameter *fosusp_parameter(int i)
{
    return i >= 0 && i < PARAMETER_COUNT ? &parameters[i] : NULL;
}

FOSUSP_API const FosuspOutput *fosusp_output(int i) { return i >= 0 && i < OUTPUT_COUNT ? &outputs[i] : NULL; }

/* --- validation ---------------------------------------------------------------------------------- */

FOSUSP_API int fosusp_check_parameter(int i, double value, char *message, size_t size)
{
    const FosuspParameter *p = fosusp_parameter(i);
    if (p == NULL) {
        say(message, size, "parameter index %d is not one of 0..%d", i, PARAMETER_COUNT - 1);
        return FOSUSP_REFUSED;
    }
    int ok = isfinite(value) && !(value < p->low || (p->low_open && value == p->low)) &&
             !(value > p->high || (p->high_open && value == p->high));
    if (p->type == FOSUSP_INTEGER)
        ok = ok && value == floor(value);
    if (ok)
        return FOSUSP_OK;
    char shown[40];
    if (p->type == FOSUSP_INTEGER && isfinite(value) && value == floor(value) && fabs(value) < 1e15)
        snprintf(shown, sizeof shown, "%lld", (long long)value);
    else
        repr(value, shown, sizeof shown);
    say(message, size, "%s = %s is not allowed; allowed: %s", p->name, shown, p->allowed);
    return FOSUSP_REFUSED;
}

/* Upper bound of the undamped natural frequencies without inerter [rad/s] (trace of M^-1 K). */
static double fastest_mode(const double *v)
{
    return sqrt(v[P_K1] / v[P_M1] + (v[P_K1] + v[P_KT]) / v[P_M2]);
}

FOSUSP_API int fosusp_check_parameters(const double *v, char *message, size_t size)
{
    for (int i = 0; i < PARAMETER_COUNT; i++)
        if (fosusp_check_parameter(i, v[i], message, size) != FOSUSP_OK)
            return FOSUSP_REFUSED;
    if (v[P_LAMBDA_MIN] > v[P_LAMBDA_MAX]) {
        char low[40], high[40];
        repr(v[P_LAMBDA_MIN], low, sizeof low);
        repr(v[P_LAMBDA_MAX], high, sizeof high);
        say(message, size, "lambda_min = %s exceeds lambda_max = %s; allowed: 0 <= lambda_min <= lambda_max", low,
            high);
        return FOSUSP_REFUSED;
    }
    double omega = fastest_mode(v);
    if (v[P_CONTROL] == 1.0 && omega * v[P_INTERNAL_STEP] > 1.0) {
        /* the switched scheme is measured to inject energy once omega h exceeds about 2 */
        char step[40], mode[32], bound[32];
        repr(v[P_INTERNAL_STEP], step, sizeof step);
        format_number(mode, sizeof mode, "%.*g", 6, omega);
        format_number(bound, sizeof bound, "%.*g", 6, 1.0 / omega);
        say(message, size, "internal_step = %s s is not allowed with control = 1 (AVS) for these masses and "
            "stiffnesses: their fastest mode, %s rad/s, needs internal_step <= %s s; allowed: internal_step <= "
            "1 / sqrt(k1/m1 + (k1 + kt)/m2)", step, mode, bound);
        return FOSUSP_REFUSED;
    }
    return FOSUSP_OK;
}

/* --- the memories -------------------------------------------------------------------------------- */

/* A fast memory for order alpha, accurate to tolerance on [tau_min, tau_max]: one allocation for the
   record, and one for the kernel, the history vector, its backup and the coefficient slots. */
FOSUSP_API Memory *fosusp_fast_memory_new(double alpha, double tau_min, double tau_max, double tolerance)
{
    int size = soe_build(alpha, tau_min, tau_max, tolerance, NULL, NULL, 0);
    Memory *m = calloc(1, sizeof *m);
    double *block = calloc((size_t)size * (4 + 4 * COEFFICIENT_SLOTS), sizeof(double));
    if (m == NULL || block == NULL) {
        free(m);
        free(block);
        return NULL;
    }
    m->size = size;
    m->alpha = alpha;
    m->gamma1 = tgamma(1.0 - alpha);
    m->tau_min = tau_min;
    m->tau_max = tau_max;
    m->tolerance = tolerance;
    m->rates = block;
    m->weights = block + size;
    m->u = block + 2 * size;
    m->backup = block + 3 * size;
    for (int k = 0; k < COEFFICIENT_SLOTS; k++) {
        double *slot = block + (size_t)size * (4 + 4 * k);
        m->slot[k].decay = slot;
        m->slot[k].wdecay = slot + size;
        m->slot[k].fold_p = slot + 2 * size;
        m->slot[k].fold_q = slot + 3 * size;
        m->slot[k].dt = NAN;
    }
    soe_build(alpha, tau_min, tau_max, tolerance, m->rates, m->weights, size);
    return m;
}

FOSUSP_API void fosusp_fast_memory_free(Memory *m)
{
    if (m) {
        free(m->rates);
        free(m);
    }
}

/* An independent copy of a fast memory (kernel, history, recent intervals, cached coefficients). */
FOSUSP_API Memory *fosusp_fast_memory_copy(const Memory *m)
{
    Memory *copy = fosusp_fast_memory_new(m->alpha, m->tau_min, m->tau_max, m->tolerance);
    if (copy == NULL)
        return NULL;
    /* the block (kernel, history, backup, coefficient arrays), then the record with the copy's pointers */
    memcpy(copy->rates, m->rates, (size_t)m->size * (4 + 4 * COEFFICIENT_SLOTS) * sizeof(double));
    for (int k = 0; k < COEFFICIENT_SLOTS; k++) {
        Coefficients *c = &copy->slot[k];
        const Coefficients *o = &m->slot[k];
        c->dt = o->dt;
        c->prev_start = o->prev_start;
        c->prev_end = o->prev_end;
        c->w_start = o->w_start;
        c->w_end = o->w_end;
    }
    copy->slots = m->slots;
    copy->next_slot = m->next_slot;
    copy->use = m->use ? copy->slot + (m->use - m->slot) : NULL;
    copy->recent = m->recent;
    memcpy(copy->length, m->length, sizeof m->length);
    memcpy(copy->start, m->start, sizeof m->start);
    memcpy(copy->end, m->end, sizeof m->end);
    memcpy(copy->age, m->age, sizeof m->age);
    return copy;
}

/* Point the memory at the coefficients of substeps of length dt (computed once per length into one of
   the slots, which are reused in turn). */
static int same_step(double dt, double reference)
{
    return fabs(dt - reference) <= FOSUSP_SAME_STEP * reference;
}

FOSUSP_API const Coefficients *fosusp_memory_use(Memory *m, double dt)
{
    if (m->use && same_step(dt, m->use->dt))
        return m->use;
    for (int k = 0; k < m->slots; k++)
        if (same_step(dt, m->slot[k].dt))
            return m->use = &m->slot[k];
    Coefficients *c = &m->slot[m->next_slot];
    m->next_slot = (m->next_slot + 1) % COEFFICIENT_SLOTS;
    if (m->slots < COEFFICIENT_SLOTS)
        m->slots += 1;
    soe_coefficients(m, dt, c);
    return m->use = c;
}

FOSUSP_API ExactMemory *fosusp_exact_memory_new(double alpha)
{
    ExactMemory *e = calloc(1, sizeof *e);
    if (e) {
        e->alpha = alpha;
        e->gamma1 = tgamma(1.0 - alpha);
    }
    return e;
}

FOSUSP_API void fosusp_exact_memory_free(ExactMemory *e)
{
    if (e) {
        free(e->lengths);
        free(e->sigma);
        free(e->kappa);
        free(e);
    }
}

/* Room for n more intervals; FOSUSP_NO_MEMORY (nothing changed) when it cannot be had. */
FOSUSP_API int fosusp_exact_memory_reserve(ExactMemory *e, long long n)
{
    long long need = e->steps + n;
    if (need <= e->capacity)
        return FOSUSP_OK;
    long long capacity = e->capacity ? e->capacity : 1024;
    while (capacity < need)
        capacity *= 2;
    if ((unsigned long long)capacity > SIZE_MAX / sizeof(double))
        return FOSUSP_NO_MEMORY;
    double *arrays[3] = {e->lengths, e->sigma, e->kappa};
    for (int k = 0; k < 3; k++) {
        double *grown = realloc(arrays[k], (size_t)capacity * sizeof(double));
        if (grown == NULL) {
            e->lengths = arrays[0];
            e->sigma = arrays[1];
            e->kappa = arrays[2];
            return FOSUSP_NO_MEMORY;
        }
        arrays[k] = grown;
    }
    e->lengths = arrays[0];
    e->sigma = arrays[1];
    e->kappa = arrays[2];
    e->capacity = capacity;
    return FOSUSP_OK;
}

static ExactMemory *exact_memory_copy(const ExactMemory *e)
{
    ExactMemory *copy = fosusp_exact_memory_new(e->alpha);
    if (copy == NULL || fosusp_exact_memory_reserve(copy, e->steps) != FOSUSP_OK) {
        fosusp_exact_memory_free(copy);
        return NULL;
    }
    size_t bytes = (size_t)e->steps * sizeof(double);
    if (bytes) {
        memcpy(copy->lengths, e->lengths, bytes);
        memcpy(copy->sigma, e->sigma, bytes);
        memcpy(copy->kappa, e->kappa, bytes);
    }
    copy->steps = e->steps;
    return copy;
}

/* The memories one interval at a time (the tests and benchmarks of the memory itself use these). */
FOSUSP_API void fosusp_newest_weights(double alpha, double dt, double *out)
{
    interval_weights(alpha, tgamma(1.0 - alpha), 0.0, dt, &out[0], &out[1]);
}
FOSUSP_API double fosusp_fast_memory_history(Memory *m, double dt)
{
    fosusp_memory_use(m, dt);
    return memory_history(m, dt);
}
FOSUSP_API void fosusp_fast_memory_push(Memory *m, double dt, double start, double end)
{
    fosusp_memory_use(m, dt);
    memory_push(m, dt, start, end);
}
FOSUSP_API int fosusp_fast_memory_kernel(const Memory *m, const double **rates, const double **weights)
{
    *rates = m->rates;
    *weights = m->weights;
    return m->size;
}
FOSUSP_API double *fosusp_fast_memory_vector(Memory *m) { return m->u; }
FOSUSP_API long long fosusp_exact_memory_steps(const ExactMemory *e) { return e->steps; }
FOSUSP_API double fosusp_exact_memory_history(const ExactMemory *e, double dt) { return exact_history(e, dt); }
FOSUSP_API int fosusp_exact_memory_push(ExactMemory *e, double dt, double start, double end)
{
    if (fosusp_exact_memory_reserve(e, 1) != FOSUSP_OK)
        return FOSUSP_NO_MEMORY;
    exact_push(e, dt, start, end);
    return FOSUSP_OK;
}
/* Append n intervals given by their lengths, means and slopes of g (a long history built at once). */
FOSUSP_API int fosusp_exact_memory_append(ExactMemory *e, long long n, const double *lengths, const double *sigma,
                                          const double *kappa)
{
    if (n < 0 || fosusp_exact_memory_reserve(e, n) != FOSUSP_OK)
        return FOSUSP_NO_MEMORY;
    size_t bytes = (size_t)n * sizeof(double);
    if (bytes) {
        memcpy(e->lengths + e->steps, lengths, bytes);
        memcpy(e->sigma + e->steps, sigma, bytes);
        memcpy(e->kappa + e->steps, kappa, bytes);
    }
    e->steps += n;
    return FOSUSP_OK;
}

/* --- the model ----------------------------------------------------------------------------------- */

struct FosuspModel {
    double parameters[PARAMETER_COUNT];
    Car car;
    Memory *memory;          /* fast memory (or NULL) */
    ExactMemory *exact;      /* exact memory (or NULL); neither for mu = 2 */
};

FOSUSP_API void fosusp_model_free(FosuspModel *model)
{
    if (model) {
        fosusp_fast_memory_free(model->memory);
        fosusp_exact_memory_free(model->exact);
        free(model);
    }
}

/* Give the record the coefficients of substeps of length dt: the newest interval's weights and the memory's
   interval length (those of a cached length within FOSUSP_SAME_STEP of dt for the fast memory; 1 and 0 for
   the ordinary inerter, which has no memory), and the lagged valve's decay. */
static void use_substep(FosuspModel *model, double dt)
{
    Car *car = &model->car;
    if (model->memory) {
        const Coefficients *c = fosusp_memory_use(model->memory, dt);
        car->w_start = c->w_start;
        car->w_end = c->w_end;
        car->coefficient_dt = c->dt;
    } else if (model->exact) {
        interval_weights(model->exact->alpha, model->exact->gamma1, 0.0, dt, &car->w_start, &car->w_end);
        car->coefficient_dt = dt;
    } else {
        car->w_start = 0.0;
        car->w_end = 1.0;
        car->coefficient_dt = dt;
    }
    double tau = model->parameters[P_VALVE_TIME_CONSTANT];
    if (tau > 0.0)
        car->valve_decay = exp(-dt / tau);
    car->substep = dt;
}

/* w_end of a substep of internal_step (the outputs' weight of a new input; 1 for the ordinary inerter) */
static double output_weight(const FosuspModel *model)
{
    double h = model->parameters[P_INTERNAL_STEP], w_start, w_end = 1.0;
    if (model->memory)
        interval_weights(model->memory->alpha, model->memory->gamma1, 0.0, h, &w_start, &w_end);
    else if (model->exact)
        interval_weights(model->exact->alpha, model->exact->gamma1, 0.0, h, &w_start, &w_end);
    return w_end;
}

/* Forget the step plan (the next step plans its substeps and takes their coefficients afresh). */
static void forget_plan(Car *car)
{
    car->duration = NAN;
    car->substep = NAN;
}

FOSUSP_API FosuspModel *fosusp_model_new(const double *v, double start_time, char *message, size_t size)
{
    if (fosusp_check_parameters(v, message, size) != FOSUSP_OK)
        return NULL;
    FosuspModel *model = calloc(1, sizeof *model);
    if (model == NULL) {
        say(message, size, "the model could not be created: out of memory");
        return NULL;
    }
    memcpy(model->parameters, v, sizeof model->parameters);
    double mu = v[P_MU], h = v[P_INTERNAL_STEP];
    if (mu != 2.0) {
        if (v[P_FRACTIONAL_MEMORY] == 1.0)
            model->exact = fosusp_exact_memory_new(mu - 1.0);
        else
            model->memory = fosusp_fast_memory_new(mu - 1.0, h / MEMORY_RANGE_DIVISOR, v[P_MEMORY_HORIZON],
                                                   v[P_MEMORY_TOLERANCE]);
        if (model->exact == NULL && model->memory == NULL) {
            fosusp_model_free(model);
            say(message, size, "the model could not be created: out of memory for its fractional memory");
            return NULL;
        }
    }
    Car *car = &model->car;
    car->m1 = v[P_M1];
    car->m2 = v[P_M2];
    car->c = v[P_C];
    car->k1 = v[P_K1];
    car->kt = v[P_KT];
    car->b_max = v[P_LAMBDA_MAX] * v[P_M1];
    car->b_min = v[P_LAMBDA_MIN] * v[P_M1];
    car->valve = v[P_CONTROL] == 0.0 ? VALVE_PASSIVE : (v[P_VALVE_TIME_CONSTANT] > 0.0 ? VALVE_LAGGED : VALVE_IDEAL);
    car->mode = MODE_MAX;
    car->b = car->command = car->b_max;
    car->memory = model->memory;
    car->exact = model->exact;
    car->time = start_time;
    use_substep(model, h);
    car->w_output = output_weight(model);
    forget_plan(car);   /* no step planned yet */
    return model;
}

FOSUSP_API FosuspModel *fosusp_model_copy(const FosuspModel *model)
{
    FosuspModel *copy = malloc(sizeof *copy);
    if (copy == NULL)
        return NULL;
    *copy = *model;
    copy->memory = model->memory ? fosusp_fast_memory_copy(model->memory) : NULL;
    copy->exact = model->exact ? exact_memory_copy(model->exact) : NULL;
    if ((model->memory && !copy->memory) || (model->exact && !copy->exact)) {
        fosusp_model_free(copy);
        return NULL;
    }
    copy->car.memory = copy->memory;
    copy->car.exact = copy->exact;
    return copy;
}

FOSUSP_API double fosusp_model_time(const FosuspModel *model) { return model->car.time; }

/* the kernel's record and the fast memory (NULL if none), for the Python binding's tests of the internals */
FOSUSP_API Car *fosusp_model_car(FosuspModel *model) { return &model->car; }
FOSUSP_API Memory *fosusp_model_memory(FosuspModel *model) { return model->memory; }

FOSUSP_API int fosusp_check_input(double x0, char *message, size_t size)
{
    if (fabs(x0) <= MAX_ROAD_INPUT)   /* NaN-safe */
        return FOSUSP_OK;
    char shown[40];
    repr(x0, shown, sizeof shown);
    if (!isfinite(x0))
        say(message, size, "road input x0 = %s is not allowed; it must be a finite number [m]", shown);
    else
        say(message, size, "road input x0 = %s is not allowed; allowed: |x0| <= %g m", shown, MAX_ROAD_INPUT);
    return FOSUSP_REFUSED;
}

FOSUSP_API int fosusp_check_slope(double slope, char *message, size_t size)
{
    if (isfinite(slope))
        return FOSUSP_OK;
    char shown[40];
    repr(slope, shown, sizeof shown);
    say(message, size, "the derivative of the road input x0 = %s m/s is not allowed; it must be a finite number",
        shown);
    return FOSUSP_REFUSED;
}

/* the tolerance of the current-time check: a millionth of the last step, and a few units in the last place of
   the time (a master's t0 + k h and its accumulated sum both lie within it) */
static double time_tolerance(const Car *car, double current)
{
    double scale = fmax(fabs(car->time), fabs(current));
    double ulp = nextafter(scale, INFINITY) - scale;
    return 1e-6 * car->previous_duration + 4.0 * ulp;
}

FOSUSP_API int fosusp_model_align_time(FosuspModel *model, double current, char *message, size_t size)
{
    Car *car = &model->car;
    double tolerance = time_tolerance(car, current);
    if (fabs(current - car->time) <= tolerance) {   /* NaN-safe */
        car->time = current;   /* the master's clock: no drift between its sum of steps and ours */
        return FOSUSP_OK;
    }
    char shown[40], now[40];
    repr(current, shown, sizeof shown);
    repr(car->time, now, sizeof now);
    say(message, size, "the step starts at current time %s s, but the FMU is at %s s (allowed: within %.3g s, a "
        "millionth of the last step plus 4 units in the last place)", shown, now, tolerance);
    return FOSUSP_REFUSED;
}

/* Plan (and check) substeps for a communication step of duration seconds. */
static int plan_step(FosuspModel *model, double duration, char *message, size_t size)
{
    Car *car = &model->car;
    char shown[40];
    if (!(isfinite(duration) && duration > 0.0)) {
        repr(duration, shown, sizeof shown);
        say(message, size, "communication step size = %s s is not allowed; it must be finite and > 0", shown);
        return FOSUSP_REFUSED;
    }
    if (duration < DBL_MIN) {
        repr(duration, shown, sizeof shown);
        say(message, size, "communication step size = %s s is not allowed; it is too short to carry (below the "
            "smallest normal number, 2.2250738585072014e-308 s)", shown);
        return FOSUSP_REFUSED;
    }
    double h = model->parameters[P_INTERNAL_STEP];
    double count = ceil(duration / h - 1e-9);
    long long n = count < 1.0 ? 1 : (count > (double)MAX_SUBSTEPS ? MAX_SUBSTEPS + 1 : (long long)count);
    if (n > MAX_SUBSTEPS) {
        repr(duration, shown, sizeof shown);
        say(message, size, "communication step size = %s s is not allowed; it would take %.0f internal steps "
            "(more than 1e7 per call)", shown, count);
        return FOSUSP_REFUSED;
    }
    double dt = duration / (double)n;
    if (dt != car->substep)
        use_substep(model, dt);
    car->substeps = n;
    car->duration = duration;
    return FOSUSP_OK;
}

/* Undo a step's planning (the record's coefficients and the fast memory's cache as they were before it), so that a
   refused or diverged step leaves the state, cache included, exactly as it was. */
static void undo_plan(FosuspModel *model, const Car *car_before, const Memory *memory_before)
{
    Car *car = &model->car;
    double time = car->failed_time, x1 = car->failed_x1, x2 = car->failed_x2;
    *car = *car_before;
    car->failed_time = time;
    car->failed_x1 = x1;
    car->failed_x2 = x2;
    Memory *m = model->memory;
    if (m == NULL)
        return;
    for (int k = 0; k < COEFFICIENT_SLOTS; k++)   /* a slot the planning overwrote: its coefficients again */
        if (memcmp(&m->slot[k].dt, &memory_before->slot[k].dt, sizeof(double)) != 0 && k < memory_before->slots)
            soe_coefficients(m, memory_before->slot[k].dt, &m->slot[k]);
    m->slots = memory_before->slots;
    m->next_slot = memory_before->next_slot;
    m->use = memory_before->use;
}

static int step(FosuspModel *model, double x0, double slope, int slope_given, double duration, char *message,
                size_t size)
{
    Car *car = &model->car;
    char shown[40];
    if (fosusp_check_input(x0, message, size) != FOSUSP_OK)
        return FOSUSP_REFUSED;
    if (slope_given && fosusp_check_slope(slope, message, size) != FOSUSP_OK)
        return FOSUSP_REFUSED;
    if (slope_given && fosusp_check_input(x0 + slope * duration, message, size) != FOSUSP_OK) {
        char end[40];
        repr(x0 + slope * duration, end, sizeof end);
        say(message, size, "the road input x0 with its derivative reaches %s m at the step's end; allowed: |x0| <= %g m",
            end, MAX_ROAD_INPUT);
        return FOSUSP_REFUSED;
    }
    if (car->time + duration == car->time && duration > 0.0) {
        char now[40];
        repr(duration, shown, sizeof shown);
        repr(car->time, now, sizeof now);
        say(message, size, "communication step size = %s s is not allowed at t = %s s; it is too short to advance "
            "the time (below half a unit in its last place)", shown, now);
        return FOSUSP_REFUSED;
    }
    int planned = duration != car->duration;
    Car car_before;
    Memory memory_before;
    if (planned) {
        car_before = *car;
        if (model->memory)
            memory_before = *model->memory;
        if (plan_step(model, duration, message, size) != FOSUSP_OK)
            return FOSUSP_REFUSED;
    }
    int status = FOSUSP_OK;
    if (model->exact && fosusp_exact_memory_reserve(model->exact, car->substeps) != FOSUSP_OK) {
        say(message, size, "the exact fractional memory could not grow to %lld intervals (out of memory); the step "
            "was not taken", model->exact->steps + car->substeps);
        status = FOSUSP_NO_MEMORY;
    } else {
        car->input_x0 = x0;
        car->input_slope = slope_given ? slope : 0.0;
        car->slope_given = slope_given;
        if (car_advance(car) != STEP_OK) {
            char time[40], x1[40], x2[40];
            repr(car->failed_time, time, sizeof time);
            repr(car->failed_x1, x1, sizeof x1);
            repr(car->failed_x2, x2, sizeof x2);
            repr(x0, shown, sizeof shown);
            say(message, size, "the state became non-finite in the step to t = %s s (x1 = %s, x2 = %s, road input x0 = "
                "%s); the step was undone", time, x1, x2, shown);
            status = FOSUSP_DIVERGED;
        }
    }
    if (status != FOSUSP_OK && planned)
        undo_plan(model, &car_before, model->memory ? &memory_before : NULL);
    return status;
}

FOSUSP_API int fosusp_model_step(FosuspModel *model, double x0, double duration, char *message, size_t size)
{
    return step(model, x0, 0.0, 0, duration, message, size);
}

FOSUSP_API int fosusp_model_step_linear(FosuspModel *model, double x0, double slope, double duration, char *message,
                                        size_t size)
{
    return step(model, x0, slope, 1, duration, message, size);
}

FOSUSP_API void fosusp_model_outputs(const FosuspModel *model, double x0, double *reals, int *integers)
{
    car_outputs(&model->car, x0, reals, integers);
}

/* --- the serialised state ------------------------------------------------------------------------ */

static const char STATE_MAGIC[8] = {'F', 'O', 'S', 'U', 'S', 'P', 'S', 'T'};
#define BYTE_ORDER_MARK 0x01020304u

enum { MEMORY_NONE = 0, MEMORY_FAST = 1, MEMORY_EXACT = 2 };

/* the record's dynamic state, in the order it is written */
#define CAR_DOUBLES(X) X(time) X(x1) X(x2) X(v1) X(v2) X(a1) X(a2) X(frac) X(x0) X(x0_previous) \
    X(previous_duration) X(b) X(command)
#define CAR_DOUBLE_COUNT 13

typedef struct {
    unsigned char *at;
    const unsigned char *read;
    size_t left;
    int failed;
} Cursor;

static void put(Cursor *c, const void *value, size_t bytes)
{
    if (bytes == 0)
        return;
    if (c->failed || bytes > c->left) {
        c->failed = 1;
        return;
    }
    memcpy(c->at, value, bytes);
    c->at += bytes;
    c->left -= bytes;
}

static void get(Cursor *c, void *value, size_t bytes)
{
    if (bytes == 0)
        return;
    if (c->failed || bytes > c->left) {
        c->failed = 1;
        memset(value, 0, bytes);
        return;
    }
    memcpy(value, c->read, bytes);
    c->read += bytes;
    c->left -= bytes;
}

/* FNV-1a, 64 bits: detects a truncated or altered buffer (not a defence against a forger) */
static uint64_t checksum(const unsigned char *data, size_t size)
{
    uint64_t hash = 1469598103934665603ull;
    for (size_t k = 0; k < size; k++)
        hash = (hash ^ data[k]) * 1099511628211ull;
    return hash;
}

static size_t model_bytes(const FosuspModel *model)
{
    size_t bytes = CAR_DOUBLE_COUNT * sizeof(double) + sizeof(int32_t) + 2 * sizeof(int64_t) + sizeof(int32_t);
    if (model->memory)
        bytes += 5 * sizeof(int32_t) + ((size_t)model->memory->size + 4 * (size_t)model->memory->recent
                                        + (size_t)model->memory->slots) * sizeof(double);
    else if (model->exact)
        bytes += sizeof(int64_t) + 3 * (size_t)model->exact->steps * sizeof(double);
    return bytes;
}

FOSUSP_API size_t fosusp_state_size(const FosuspModel *model)
{
    size_t header = sizeof STATE_MAGIC + 3 * sizeof(uint32_t) + 16 + PARAMETER_COUNT * sizeof(double)
                    + 3 * sizeof(double) + 2 * sizeof(int32_t);
    return header + (model ? model_bytes(model) : 0) + sizeof(uint64_t);
}

FOSUSP_API int fosusp_state_save(const double *v, const FosuspModel *model, double x0, double slope,
                                 double start_time, int phase, unsigned char *buffer, size_t size)
{
    size_t total = fosusp_state_size(model);
    if (size < total)
        return FOSUSP_REFUSED;
    Cursor c = {buffer, NULL, total - sizeof(uint64_t), 0};
    uint32_t format = STATE_FORMAT, order = BYTE_ORDER_MARK, count = PARAMETER_COUNT;
    char version[16] = {0};
    snprintf(version, sizeof version, "%s", MODEL_VERSION);
    put(&c, STATE_MAGIC, sizeof STATE_MAGIC);
    put(&c, &format, sizeof format);
    put(&c, &order, sizeof order);
    put(&c, version, sizeof version);
    put(&c, &count, sizeof count);
    put(&c, model ? model->parameters : v, PARAMETER_COUNT * sizeof(double));
    put(&c, &x0, sizeof x0);
    put(&c, &slope, sizeof slope);
    put(&c, &start_time, sizeof start_time);
    int32_t phase32 = phase, has_model = model != NULL;
    put(&c, &phase32, sizeof phase32);
    put(&c, &has_model, sizeof has_model);
    if (model) {
        const Car *car = &model->car;
#define PUT_DOUBLE(name) put(&c, &car->name, sizeof(double));
        CAR_DOUBLES(PUT_DOUBLE)
#undef PUT_DOUBLE
        int32_t mode = car->mode, kind = model->memory ? MEMORY_FAST : (model->exact ? MEMORY_EXACT : MEMORY_NONE);
        int64_t switches = car->switch_count, transitions = car->transitions;
        put(&c, &mode, sizeof mode);
        put(&c, &switches, sizeof switches);
        put(&c, &transitions, sizeof transitions);
        put(&c, &kind, sizeof kind);
        if (model->memory) {
            const Memory *m = model->memory;
            int32_t n = m->size, recent = m->recent;
            put(&c, &n, sizeof n);
            put(&c, m->u, (size_t)n * sizeof(double));
            put(&c, &recent, sizeof recent);
            put(&c, m->length, (size_t)recent * sizeof(double));
            put(&c, m->start, (size_t)recent * sizeof(double));
            put(&c, m->end, (size_t)recent * sizeof(double));
            put(&c, m->age, (size_t)recent * sizeof(double));
            /* the cached substep lengths (the coefficients are recomputed from them on restore) */
            int32_t slots = m->slots, next = m->next_slot, use = m->use ? (int32_t)(m->use - m->slot) : -1;
            put(&c, &slots, sizeof slots);
            put(&c, &next, sizeof next);
            put(&c, &use, sizeof use);
            for (int k = 0; k < slots; k++)
                put(&c, &m->slot[k].dt, sizeof(double));
        } else if (model->exact) {
            const ExactMemory *e = model->exact;
            int64_t steps = e->steps;
            size_t bytes = (size_t)steps * sizeof(double);
            put(&c, &steps, sizeof steps);
            put(&c, e->lengths, bytes);
            put(&c, e->sigma, bytes);
            put(&c, e->kappa, bytes);
        }
    }
    if (c.failed || c.left != 0)
        return FOSUSP_REFUSED;
    uint64_t sum = checksum(buffer, total - sizeof(uint64_t));
    memcpy(buffer + total - sizeof sum, &sum, sizeof sum);
    return FOSUSP_OK;
}

static int all_finite(const double *values, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!isfinite(values[k]))
            return 0;
    return 1;
}

/* Read the fast memory's record (history vector, recent intervals, cached substep lengths). */
static int restore_fast_memory(Cursor *c, Memory *m, double longest, char *message, size_t size)
{
    int32_t n, recent, slots, next, use;
    get(c, &n, sizeof n);
    if (n != m->size) {
        say(message, size, "the state's fast memory has %d exponentials, its parameters give %d", (int)n, m->size);
        return FOSUSP_REFUSED;
    }
    get(c, m->u, (size_t)n * sizeof(double));
    get(c, &recent, sizeof recent);
    if (c->failed || recent < 0 || recent > RECENT_CAPACITY) {
        say(message, size, "the state's fast memory is truncated or holds %d recent intervals (0..%d)", (int)recent,
            RECENT_CAPACITY);
        return FOSUSP_REFUSED;
    }
    m->recent = recent;
    get(c, m->length, (size_t)recent * sizeof(double));
    get(c, m->start, (size_t)recent * sizeof(double));
    get(c, m->end, (size_t)recent * sizeof(double));
    get(c, m->age, (size_t)recent * sizeof(double));
    int ok = !c->failed && all_finite(m->u, (size_t)n) && all_finite(m->length, (size_t)recent) &&
             all_finite(m->start, (size_t)recent) && all_finite(m->end, (size_t)recent) &&
             all_finite(m->age, (size_t)recent) && (recent == 0 || m->age[recent - 1] == 0.0);
    for (int j = 0; ok && j < recent; j++)   /* ages may be equal: a step too short to change a sum */
        ok = m->length[j] > 0.0 && m->length[j] <= longest && (j == 0 || m->age[j] <= m->age[j - 1]);
    if (!ok) {
        say(message, size, "the state's fast memory holds non-finite values or recent intervals that are not of "
            "positive length up to internal_step, oldest first, aged down to 0");
        return FOSUSP_REFUSED;
    }
    get(c, &slots, sizeof slots);
    get(c, &next, sizeof next);
    get(c, &use, sizeof use);
    if (c->failed || slots < 0 || slots > COEFFICIENT_SLOTS || next < 0 || next >= COEFFICIENT_SLOTS ||
        use < -1 || use >= slots) {
        say(message, size, "the state's fast memory has %d cached substep lengths (0..%d), next %d, in use %d",
            (int)slots, COEFFICIENT_SLOTS, (int)next, (int)use);
        return FOSUSP_REFUSED;
    }
    for (int k = 0; k < slots; k++) {
        double dt;
        get(c, &dt, sizeof dt);
        if (c->failed || !(dt >= DBL_MIN && dt <= longest)) {
            say(message, size, "the state's fast memory caches a substep length %.17g s outside (0, internal_step]",
                dt);
            return FOSUSP_REFUSED;
        }
        soe_coefficients(m, dt, &m->slot[k]);
    }
    m->slots = slots;
    m->next_slot = next;
    m->use = use >= 0 ? &m->slot[use] : NULL;
    return FOSUSP_OK;
}

/* Read the exact memory's record (every interval). */
static int restore_exact_memory(Cursor *c, ExactMemory *e, double longest, char *message, size_t size)
{
    int64_t steps;
    get(c, &steps, sizeof steps);
    if (c->failed || steps < 0 || (uint64_t)steps > c->left / (3 * sizeof(double))) {
        say(message, size, "the state's exact memory is truncated");
        return FOSUSP_REFUSED;
    }
    if (fosusp_exact_memory_reserve(e, steps) != FOSUSP_OK) {
        say(message, size, "the state's exact memory of %lld intervals does not fit in memory", (long long)steps);
        return FOSUSP_NO_MEMORY;
    }
    size_t bytes = (size_t)steps * sizeof(double);
    get(c, e->lengths, bytes);
    get(c, e->sigma, bytes);
    get(c, e->kappa, bytes);
    e->steps = steps;
    int ok = !c->failed && all_finite(e->lengths, (size_t)steps) && all_finite(e->sigma, (size_t)steps) &&
             all_finite(e->kappa, (size_t)steps);
    for (int64_t j = 0; ok && j < steps; j++)
        ok = e->lengths[j] > 0.0 && e->lengths[j] <= longest;
    if (!ok) {
        say(message, size, "the state's exact memory holds non-finite values or intervals not of positive length up "
            "to internal_step");
        return FOSUSP_REFUSED;
    }
    return FOSUSP_OK;
}

/* A restored record as a whole against what the model can reach: the valve's inertance and command within
   [b_min, b_max] in a mode its kind has, inputs within range, finite outputs. */
static int check_reachable(const FosuspModel *model, char *message, size_t size)
{
    const Car *car = &model->car;
    double low = car->b_min, high = car->b_max;
    int valve_ok = car->b >= low && car->b <= high && car->command >= low && car->command <= high;
    if (car->valve == VALVE_PASSIVE)
        valve_ok = car->mode == MODE_MAX && car->b == high && car->command == high;
    else if (car->valve == VALVE_IDEAL)
        valve_ok = valve_ok && car->b == car->command;
    if (!valve_ok) {
        say(message, size, "the state's valve (mode %d, inertance %.17g kg, command %.17g kg) is not one its parameters "
            "allow (inertances in [%.17g, %.17g] kg)", car->mode, car->b, car->command, low, high);
        return FOSUSP_REFUSED;
    }
    if (!(fabs(car->x0) <= MAX_ROAD_INPUT && fabs(car->x0_previous) <= MAX_ROAD_INPUT &&
          car->previous_duration >= 0.0 && car->transitions >= car->switch_count)) {
        say(message, size, "the state's road inputs (%.17g, %.17g m; allowed |x0| <= %g m), last step %.17g s (>= 0) or "
            "valve counters %lld events, %lld transitions (events <= transitions) are out of range", car->x0,
            car->x0_previous, MAX_ROAD_INPUT, car->previous_duration, car->switch_count, car->transitions);
        return FOSUSP_REFUSED;
    }
    double reals[REAL_OUTPUT_COUNT];
    int integers[OUTPUT_COUNT - REAL_OUTPUT_COUNT];
    car_outputs(car, car->x0, reals, integers);
    if (!all_finite(reals, REAL_OUTPUT_COUNT)) {
        say(message, size, "the state's values give non-finite outputs");
        return FOSUSP_REFUSED;
    }
    return FOSUSP_OK;
}

/* Read the model's dynamic state into model (built from the state's parameters); a message on refusal. */
static int restore_model(Cursor *c, FosuspModel *model, char *message, size_t size)
{
    Car *car = &model->car;
    double values[CAR_DOUBLE_COUNT];
    get(c, values, sizeof values);
    int32_t mode, kind;
    int64_t switches, transitions;
    get(c, &mode, sizeof mode);
    get(c, &switches, sizeof switches);
    get(c, &transitions, sizeof transitions);
    get(c, &kind, sizeof kind);
    if (c->failed) {
        say(message, size, "the state ends inside the model's record");
        return FOSUSP_REFUSED;
    }
    if (!all_finite(values, CAR_DOUBLE_COUNT)) {
        say(message, size, "the state's model record holds non-finite values");
        return FOSUSP_REFUSED;
    }
    if (mode < MODE_MIN || mode > MODE_SLIDING || switches < 0 || transitions < 0) {
        say(message, size, "the state's valve mode %d (0, 1 or 2) or counters %lld, %lld (>= 0) are out of range",
            (int)mode, (long long)switches, (long long)transitions);
        return FOSUSP_REFUSED;
    }
    int expected = model->memory ? MEMORY_FAST : (model->exact ? MEMORY_EXACT : MEMORY_NONE);
    if (kind != expected) {
        say(message, size, "the state's fractional memory (kind %d) does not match its parameters (kind %d)",
            (int)kind, expected);
        return FOSUSP_REFUSED;
    }
    /* the longest substep the planning makes (ceil(duration / h - 1e-9) substeps) */
    double longest = model->parameters[P_INTERNAL_STEP] * (1.0 + 1e-6);
    int status = FOSUSP_OK;
    if (model->memory)
        status = restore_fast_memory(c, model->memory, longest, message, size);
    else if (model->exact)
        status = restore_exact_memory(c, model->exact, longest, message, size);
    if (status != FOSUSP_OK)
        return status;
    int k = 0;
#define GET_DOUBLE(name) car->name = values[k++];
    CAR_DOUBLES(GET_DOUBLE)
#undef GET_DOUBLE
    car->mode = mode;
    car->switch_count = switches;
    car->transitions = transitions;
    forget_plan(car);
    return check_reachable(model, message, size);
}

FOSUSP_API int fosusp_state_restore(const unsigned char *buffer, size_t size, double *v, FosuspModel **model_out,
                                    double *x0, double *slope, double *start_time, int *phase, char *message,
                                    size_t msize)
{
    *model_out = NULL;
    if (buffer != NULL && size >= sizeof STATE_MAGIC && size < sizeof STATE_MAGIC + sizeof(uint64_t) + 16 &&
        memcmp(buffer, STATE_MAGIC, sizeof STATE_MAGIC) == 0) {
        say(message, msize, "the serialised state of %lu bytes is truncated", (unsigned long)size);
        return FOSUSP_REFUSED;
    }
    if (buffer == NULL || size < sizeof STATE_MAGIC || memcmp(buffer, STATE_MAGIC, sizeof STATE_MAGIC) != 0) {
        say(message, msize, "the buffer of %lu bytes is not a serialised state of this model (it does not start "
            "with \"FOSUSPST\")", (unsigned long)size);
        return FOSUSP_REFUSED;
    }
    uint64_t sum;
    memcpy(&sum, buffer + size - sizeof sum, sizeof sum);
    Cursor c = {NULL, buffer + sizeof STATE_MAGIC, size - sizeof STATE_MAGIC - sizeof sum, 0};
    uint32_t format, order, count;
    char version[16];
    get(&c, &format, sizeof format);
    get(&c, &order, sizeof order);
    get(&c, version, sizeof version);
    version[sizeof version - 1] = '\0';
    get(&c, &count, sizeof count);
    if (c.failed || order != BYTE_ORDER_MARK) {
        say(message, msize, "the serialised state was written on a machine of another byte order, or is truncated");
        return FOSUSP_REFUSED;
    }
    if (format != STATE_FORMAT || strcmp(version, MODEL_VERSION) != 0) {
        say(message, msize, "the serialised state is of model version %s (format %u); this FMU is version %s "
            "(format %u) and reads only its own", version, (unsigned)format, MODEL_VERSION, STATE_FORMAT);
        return FOSUSP_REFUSED;
    }
    if (checksum(buffer, size - sizeof sum) != sum) {
        say(message, msize, "the serialised state of %lu bytes fails its checksum (truncated or altered)",
            (unsigned long)size);
        return FOSUSP_REFUSED;
    }
    double values[PARAMETER_COUNT], input, rate, start;
    int32_t phase32, has_model;
    if (count != PARAMETER_COUNT) {
        say(message, msize, "the serialised state has %u parameters, this model %d", (unsigned)count, PARAMETER_COUNT);
        return FOSUSP_REFUSED;
    }
    get(&c, values, sizeof values);
    get(&c, &input, sizeof input);
    get(&c, &rate, sizeof rate);
    get(&c, &start, sizeof start);
    get(&c, &phase32, sizeof phase32);
    get(&c, &has_model, sizeof has_model);
    if (c.failed) {
        say(message, msize, "the serialised state is truncated");
        return FOSUSP_REFUSED;
    }
    /* before initialisation the parameters are being set one by one: each must be allowed, the set as a whole
       only once the model is built from it */
    char reason[FOSUSP_MESSAGE_SIZE];
    int refused = has_model ? fosusp_check_parameters(values, reason, sizeof reason) != FOSUSP_OK : 0;
    for (int i = 0; !has_model && !refused && i < PARAMETER_COUNT; i++)
        refused = fosusp_check_parameter(i, values[i], reason, sizeof reason) != FOSUSP_OK;
    if (refused) {
        say(message, msize, "the serialised state's parameters are refused: %s", reason);
        return FOSUSP_REFUSED;
    }
    if (!isfinite(input) || isinf(rate) || !isfinite(start)) {
        say(message, msize, "the serialised state's input, its derivative or the start time is not finite");
        return FOSUSP_REFUSED;
    }
    FosuspModel *model = NULL;
    if (has_model) {
        model = fosusp_model_new(values, start, reason, sizeof reason);
        if (model == NULL) {
            say(message, msize, "the serialised state's model cannot be built: %s", reason);
            return FOSUSP_NO_MEMORY;
        }
        int status = restore_model(&c, model, reason, sizeof reason);
        if (status == FOSUSP_OK && c.left != 0) {
            snprintf(reason, sizeof reason, "%lu bytes follow the model's record", (unsigned long)c.left);
            status = FOSUSP_REFUSED;
        }
        if (status != FOSUSP_OK) {
            fosusp_model_free(model);
            say(message, msize, "the serialised state is refused: %s", reason);
            return status;
        }
    } else if (c.left != 0) {
        say(message, msize, "the serialised state is refused: %lu bytes follow a state without a model",
            (unsigned long)c.left);
        return FOSUSP_REFUSED;
    }
    memcpy(v, values, sizeof values);
    *model_out = model;
    *x0 = input;
    *slope = rate;
    *start_time = start;
    *phase = phase32;
    return FOSUSP_OK;
}
