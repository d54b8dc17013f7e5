/* The serialised model state (model.h): one format for memory and disk, every packaging and platform of one
   version; written field by field with its checksum, read back with every value checked against what the
   model can reach. */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core.h"


#define STATE_FORMAT 2u

static const char STATE_MAGIC[8] = {'F', 'O', 'S', 'U', 'S', 'P', 'S', 'T'};
#define BYTE_ORDER_MARK 0x01020304u

enum { MEMORY_NONE = 0, MEMORY_FAST = 1, MEMORY_EXACT = 2 };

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
        core_say(message, size, "the state's fast memory has %d exponentials, its parameters give %d", (int)n, m->size);
        return FOSUSP_REFUSED;
    }
    get(c, m->u, (size_t)n * sizeof(double));
    m->summed = NULL;
    m->marked = 0;
    get(c, &recent, sizeof recent);
    if (c->failed || recent < 0 || recent > RECENT_CAPACITY) {
        core_say(message, size, "the state's fast memory is truncated or holds %d recent intervals (0..%d)", (int)recent,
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
        core_say(message, size, "the state's fast memory holds non-finite values or recent intervals that are not of "
            "positive length up to internal_step, oldest first, aged down to 0");
        return FOSUSP_REFUSED;
    }
    get(c, &slots, sizeof slots);
    get(c, &next, sizeof next);
    get(c, &use, sizeof use);
    if (c->failed || slots < 0 || slots > COEFFICIENT_SLOTS || next < 0 || next >= COEFFICIENT_SLOTS ||
        use < -1 || use >= slots) {
        core_say(message, size, "the state's fast memory has %d cached substep lengths (0..%d), next %d, in use %d",
            (int)slots, COEFFICIENT_SLOTS, (int)next, (int)use);
        return FOSUSP_REFUSED;
    }
    for (int k = 0; k < slots; k++) {
        double dt;
        get(c, &dt, sizeof dt);
        if (c->failed || !(dt >= DBL_MIN && dt <= longest)) {
            core_say(message, size, "the state's fast memory caches a substep length %.17g s outside (0, internal_step]",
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
        core_say(message, size, "the state's exact memory is truncated");
        return FOSUSP_REFUSED;
    }
    if (fosusp_exact_memory_reserve(e, steps) != FOSUSP_OK) {
        core_say(message, size, "the state's exact memory of %lld intervals does not fit in memory", (long long)steps);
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
        core_say(message, size, "the state's exact memory holds non-finite values or intervals not of positive length up "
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
        core_say(message, size, "the state's valve (mode %d, inertance %.17g kg, command %.17g kg) is not one its parameters "
            "allow (inertances in [%.17g, %.17g] kg)", car->mode, car->b, car->command, low, high);
        return FOSUSP_REFUSED;
    }
    if (!(fabs(car->x0) <= MAX_ROAD_INPUT && fabs(car->x0_previous) <= MAX_ROAD_INPUT &&
          car->previous_duration >= 0.0 && car->transitions >= car->switch_count)) {
        core_say(message, size, "the state's road inputs (%.17g, %.17g m; allowed |x0| <= %g m), last step %.17g s (>= 0) or "
            "valve counters %lld events, %lld transitions (events <= transitions) are out of range", car->x0,
            car->x0_previous, MAX_ROAD_INPUT, car->previous_duration, car->switch_count, car->transitions);
        return FOSUSP_REFUSED;
    }
    double reals[REAL_OUTPUT_COUNT];
    int integers[OUTPUT_COUNT - REAL_OUTPUT_COUNT];
    car_outputs(car, car->x0, reals, integers);
    if (!all_finite(reals, REAL_OUTPUT_COUNT)) {
        core_say(message, size, "the state's values give non-finite outputs");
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
        core_say(message, size, "the state ends inside the model's record");
        return FOSUSP_REFUSED;
    }
    if (!all_finite(values, CAR_DOUBLE_COUNT)) {
        core_say(message, size, "the state's model record holds non-finite values");
        return FOSUSP_REFUSED;
    }
    if (mode < MODE_MIN || mode > MODE_SLIDING || switches < 0 || transitions < 0) {
        core_say(message, size, "the state's valve mode %d (0, 1 or 2) or counters %lld, %lld (>= 0) are out of range",
            (int)mode, (long long)switches, (long long)transitions);
        return FOSUSP_REFUSED;
    }
    int expected = model->memory ? MEMORY_FAST : (model->exact ? MEMORY_EXACT : MEMORY_NONE);
    if (kind != expected) {
        core_say(message, size, "the state's fractional memory (kind %d) does not match its parameters (kind %d)",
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
    model_forget_plan(car);
    return check_reachable(model, message, size);
}

FOSUSP_API int fosusp_state_restore(const unsigned char *buffer, size_t size, double *v, FosuspModel **model_out,
                                    double *x0, double *slope, double *start_time, int *phase, char *message,
                                    size_t msize)
{
    *model_out = NULL;
    if (buffer != NULL && size >= sizeof STATE_MAGIC && size < sizeof STATE_MAGIC + sizeof(uint64_t) + 16 &&
        memcmp(buffer, STATE_MAGIC, sizeof STATE_MAGIC) == 0) {
        core_say(message, msize, "the serialised state of %lu bytes is truncated", (unsigned long)size);
        return FOSUSP_REFUSED;
    }
    if (buffer == NULL || size < sizeof STATE_MAGIC || memcmp(buffer, STATE_MAGIC, sizeof STATE_MAGIC) != 0) {
        core_say(message, msize, "the buffer of %lu bytes is not a serialised state of this model (it does not start "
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
        core_say(message, msize, "the serialised state was written on a machine of another byte order, or is truncated");
        return FOSUSP_REFUSED;
    }
    if (format != STATE_FORMAT || strcmp(version, MODEL_VERSION) != 0) {
        core_say(message, msize, "the serialised state is of model version %s (format %u); this FMU is version %s "
            "(format %u) and reads only its own", version, (unsigned)format, MODEL_VERSION, STATE_FORMAT);
        return FOSUSP_REFUSED;
    }
    if (checksum(buffer, size - sizeof sum) != sum) {
        core_say(message, msize, "the serialised state of %lu bytes fails its checksum (truncated or altered)",
            (unsigned long)size);
        return FOSUSP_REFUSED;
    }
    double values[PARAMETER_COUNT], input, rate, start;
    int32_t phase32, has_model;
    if (count != PARAMETER_COUNT) {
        core_say(message, msize, "the serialised state has %u parameters, this model %d", (unsigned)count, PARAMETER_COUNT);
        return FOSUSP_REFUSED;
    }
    get(&c, values, sizeof values);
    get(&c, &input, sizeof input);
    get(&c, &rate, sizeof rate);
    get(&c, &start, sizeof start);
    get(&c, &phase32, sizeof phase32);
    get(&c, &has_model, sizeof has_model);
    if (c.failed) {
        core_say(message, msize, "the serialised state is truncated");
        return FOSUSP_REFUSED;
    }
    /* before initialisation the parameters are being set one by one: each must be allowed, the set as a whole
       only once the model is built from it */
    char reason[FOSUSP_MESSAGE_SIZE];
    int refused = has_model ? fosusp_check_parameters(values, reason, sizeof reason) != FOSUSP_OK : 0;
    for (int i = 0; !has_model && !refused && i < PARAMETER_COUNT; i++)
        refused = fosusp_check_parameter(i, values[i], reason, sizeof reason) != FOSUSP_OK;
    if (refused) {
        core_say(message, msize, "the serialised state's parameters are refused: %s", reason);
        return FOSUSP_REFUSED;
    }
    if (!isfinite(input) || isinf(rate) || !isfinite(start)) {
        core_say(message, msize, "the serialised state's input, its derivative or the start time is not finite");
        return FOSUSP_REFUSED;
    }
    FosuspModel *model = NULL;
    if (has_model) {
        model = fosusp_model_new(values, start, reason, sizeof reason);
        if (model == NULL) {
            core_say(message, msize, "the serialised state's model cannot be built: %s", reason);
            return FOSUSP_NO_MEMORY;
        }
        int status = restore_model(&c, model, reason, sizeof reason);
        if (status == FOSUSP_OK && c.left != 0) {
            snprintf(reason, sizeof reason, "%lu bytes follow the model's record", (unsigned long)c.left);
            status = FOSUSP_REFUSED;
        }
        if (status != FOSUSP_OK) {
            fosusp_model_free(model);
            core_say(message, msize, "the serialised state is refused: %s", reason);
            return status;
        }
    } else if (c.left != 0) {
        core_say(message, msize, "the serialised state is refused: %lu bytes follow a state without a model",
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
