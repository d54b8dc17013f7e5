/*
 * Exercises the model core (compiled into this program from its sources) through its C API, model.h, for
 * tests/test_core_sanitizers.py, which builds it with gcc's -fsanitize=address,undefined and, separately,
 * -fsanitize=thread, and requires a clean run.  What it does:
 *
 *   - every memory kind (fast, exact, none at mu = 2) and valve (passive, ideal, lagged): models built, stepped
 *     with regular, short, clipped (1e-13 s) and (k+1) h - k h steps, with and without the road's derivative,
 *     their outputs read, copied, saved and restored (the exact memory's state before any step included:
 *     a record of no intervals);
 *   - refusals: a NaN road, a zero, subnormal and too-short step, a forged state;
 *   - two threads, each building and stepping its own models at the same time (the core keeps no global state).
 *
 * Exit status 0 when every call answered as documented; 1 with a message on stderr otherwise.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

#define CHECK(condition, what)                                                         \
    do {                                                                               \
        if (!(condition)) {                                                            \
            fprintf(stderr, "core_sanitize: %s (%s:%d)\n", what, __FILE__, __LINE__);  \
            return 1;                                                                  \
        }                                                                              \
    } while (0)

static int index_of(const char *name)
{
    for (int i = 0; i < fosusp_parameter_count(); i++)
        if (strcmp(fosusp_parameter(i)->name, name) == 0)
            return i;
    return -1;
}

static void defaults(double *v)
{
    for (int i = 0; i < fosusp_parameter_count(); i++)
        v[i] = fosusp_parameter(i)->start;
}

/* steps of every kind a master makes; 0 when all answered as documented */
static int exercise(double mu, double lambda_min, double tau, int exact)
{
    double v[64], reals[32];
    int integers[8];
    char message[FOSUSP_MESSAGE_SIZE];
    defaults(v);
    v[index_of("mu")] = mu;
    v[index_of("lambda_max")] = 0.3;
    v[index_of("lambda_min")] = lambda_min;
    v[index_of("valve_time_constant")] = tau;
    v[index_of("fractional_memory")] = exact;
    FosuspModel *model = fosusp_model_new(v, 0.0, message, sizeof message);
    CHECK(model != NULL, message);
    /* the state of a model that has not stepped (an exact memory of no intervals) */
    size_t size = fosusp_state_size(model);
    unsigned char *buffer = malloc(size);
    CHECK(buffer && fosusp_state_save(v, model, 0.0, NAN, 0.0, 1, buffer, size) == FOSUSP_OK, "save at rest");
    double restored_v[64], x0, slope, start;
    int phase;
    FosuspModel *restored = NULL;
    CHECK(fosusp_state_restore(buffer, size, restored_v, &restored, &x0, &slope, &start, &phase, message,
                               sizeof message) == FOSUSP_OK, message);
    fosusp_model_free(restored);
    free(buffer);
    double t = 0.0;
    for (int k = 0; k < 400; k++) {
        double h = k % 11 == 3 ? 1e-13 : k % 7 == 2 ? 2e-6 : (k + 1) * 1e-3 - k * 1e-3;
        double road = 0.01 * sin(20.0 * t);
        CHECK(fosusp_model_align_time(model, t, message, sizeof message) == FOSUSP_OK, message);
        int status = k % 5 == 0 ? fosusp_model_step_linear(model, road, 0.2 * cos(20.0 * t), h, message, sizeof message)
                                : fosusp_model_step(model, road, h, message, sizeof message);
        CHECK(status == FOSUSP_OK, message);
        t += h;
        fosusp_model_outputs(model, road + 1e-4, reals, integers);
        for (int i = 0; i < fosusp_real_output_count(); i++)
            CHECK(isfinite(reals[i]), "a finite output");
    }
    CHECK(fosusp_model_step(model, NAN, 1e-3, message, sizeof message) == FOSUSP_REFUSED, "NaN road refused");
    CHECK(fosusp_model_step(model, 0.0, 0.0, message, sizeof message) == FOSUSP_REFUSED, "zero step refused");
    CHECK(fosusp_model_step(model, 0.0, 5e-324, message, sizeof message) == FOSUSP_REFUSED, "subnormal refused");
    CHECK(fosusp_model_step(model, 0.0, 1e-30, message, sizeof message) == FOSUSP_REFUSED, "too short refused");
    FosuspModel *copy = fosusp_model_copy(model);
    CHECK(copy != NULL, "copy");
    size = fosusp_state_size(copy);
    buffer = malloc(size);
    CHECK(buffer && fosusp_state_save(v, copy, 0.0, NAN, 0.0, 1, buffer, size) == FOSUSP_OK, "save");
    CHECK(fosusp_state_restore(buffer, size, restored_v, &restored, &x0, &slope, &start, &phase, message,
                               sizeof message) == FOSUSP_OK, message);
    CHECK(fosusp_model_step(restored, 0.0, 1e-3, message, sizeof message) == FOSUSP_OK, message);
    fosusp_model_free(restored);
    buffer[size / 2] ^= 0x55;   /* a damaged state is refused with a message */
    CHECK(fosusp_state_restore(buffer, size, restored_v, &restored, &x0, &slope, &start, &phase, message,
                               sizeof message) == FOSUSP_REFUSED && restored == NULL, "damaged state refused");
    free(buffer);
    fosusp_model_free(copy);
    fosusp_model_free(model);
    return 0;
}

static int all_cases(void)
{
    static const double cases[][4] = {{1.7, 0.1, 0.0, 0}, {1.7, 0.1, 0.0, 1}, {1.95, 0.2, 0.002, 0},
                                      {2.0, 0.1, 0.0, 0}, {1.000001, 0.0, 0.0, 0}, {1.9999999, 0.05, 0.0, 0}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        if (exercise(cases[c][0], cases[c][1], cases[c][2], (int)cases[c][3]) != 0)
            return 1;
    return 0;
}

static void *worker(void *result)
{
    *(int *)result = all_cases();
    return NULL;
}

int main(void)
{
    pthread_t threads[2];
    int results[2] = {1, 1};
    for (int i = 0; i < 2; i++)
        if (pthread_create(&threads[i], NULL, worker, &results[i]) != 0)
            return 1;
    for (int i = 0; i < 2; i++)
        pthread_join(threads[i], NULL);
    if (results[0] || results[1])
        return 1;
    puts("core_sanitize: every call answered as documented");
    return 0;
}
