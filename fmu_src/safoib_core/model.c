/* The SA-FOIB quarter-car model (model.h): its lifecycle, the step planning and checks (the master's clock,
   the step lengths, the road input and its derivative), and the outputs.  The time stepping itself is in
   kernel.c; the tables and checks of the variables in parameters.c, the memories' records in memory.c, the
   serialised state in state.c. */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core.h"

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
void model_forget_plan(Car *car)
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
        core_say(message, size, "the model could not be created: out of memory");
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
            core_say(message, size, "the model could not be created: out of memory for its fractional memory");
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
    model_forget_plan(car);   /* no step planned yet */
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
static const char *const STATE_VALUE_NAMES[] = {
#define NAME(name) #name,
    CAR_DOUBLES(NAME)
#undef NAME
    "mode", "switch_count", "transitions"};
#define STATE_VALUE_COUNT ((int)(sizeof STATE_VALUE_NAMES / sizeof STATE_VALUE_NAMES[0]))

FOSUSP_API int fosusp_state_value_count(void) { return STATE_VALUE_COUNT; }
FOSUSP_API const char *fosusp_state_value_name(int i)
{
    return i >= 0 && i < STATE_VALUE_COUNT ? STATE_VALUE_NAMES[i] : NULL;
}

FOSUSP_API void fosusp_model_state_values(const FosuspModel *model, double *values)
{
    const Car *car = &model->car;
    int k = 0;
#define VALUE(name) values[k++] = car->name;
    CAR_DOUBLES(VALUE)
#undef VALUE
    values[k++] = car->mode;
    values[k++] = (double)car->switch_count;
    values[k] = (double)car->transitions;
}

FOSUSP_API void fosusp_model_right_limit(const FosuspModel *model, double x0, double b, double weight, double *out)
{
    fosusp_right_limit(&model->car, x0, b, weight, out);
}

FOSUSP_API int fosusp_model_recent_intervals(const FosuspModel *model)
{
    return model->memory ? model->memory->recent : 0;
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
    core_repr(current, shown, sizeof shown);
    core_repr(car->time, now, sizeof now);
    core_say(message, size, "doStep at current time %s s, but the FMU is at %s s (allowed: within %.3g s, a "
        "millionth of the last step plus 4 units in the last place)", shown, now, tolerance);
    return FOSUSP_REFUSED;
}

/* Plan (and check) substeps for a communication step of duration seconds. */
static int plan_step(FosuspModel *model, double duration, char *message, size_t size)
{
    Car *car = &model->car;
    char shown[40];
    if (!(isfinite(duration) && duration > 0.0)) {
        core_repr(duration, shown, sizeof shown);
        core_say(message, size, "communication step size = %s s is not allowed; it must be finite and > 0", shown);
        return FOSUSP_REFUSED;
    }
    if (duration < DBL_MIN) {
        core_repr(duration, shown, sizeof shown);
        core_say(message, size, "communication step size = %s s is not allowed; it is too short to carry (below the "
            "smallest normal number, 2.2250738585072014e-308 s)", shown);
        return FOSUSP_REFUSED;
    }
    double h = model->parameters[P_INTERNAL_STEP];
    double count = ceil(duration / h - 1e-9);
    long long n = count < 1.0 ? 1 : (count > (double)MAX_SUBSTEPS ? MAX_SUBSTEPS + 1 : (long long)count);
    if (n > MAX_SUBSTEPS) {
        core_repr(duration, shown, sizeof shown);
        core_say(message, size, "communication step size = %s s is not allowed; it would take %.0f internal steps "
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
        core_repr(x0 + slope * duration, end, sizeof end);
        core_say(message, size, "the road input x0 with its derivative reaches %s m at the step's end; allowed: |x0| <= %g m",
            end, MAX_ROAD_INPUT);
        return FOSUSP_REFUSED;
    }
    if (car->time + duration == car->time && duration > 0.0) {
        char now[40];
        core_repr(duration, shown, sizeof shown);
        core_repr(car->time, now, sizeof now);
        core_say(message, size, "communication step size = %s s is not allowed at t = %s s; it is too short to advance "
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
        core_say(message, size, "the exact fractional memory could not grow to %lld intervals (out of memory); the step "
            "was not taken", model->exact->steps + car->substeps);
        status = FOSUSP_NO_MEMORY;
    } else {
        car->input_x0 = x0;
        car->input_slope = slope_given ? slope : 0.0;
        car->slope_given = slope_given;
        if (car_advance(car) != STEP_OK) {
            char time[40], x1[40], x2[40];
            core_repr(car->failed_time, time, sizeof time);
            core_repr(car->failed_x1, x1, sizeof x1);
            core_repr(car->failed_x2, x2, sizeof x2);
            core_repr(x0, shown, sizeof shown);
            core_say(message, size, "the state became non-finite in the step to t = %s s (x1 = %s, x2 = %s, road input x0 = "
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
