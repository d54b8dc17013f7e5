/* The fractional memories' records (kernel.h): allocation, copies, the fast memory's cached coefficients per
   substep length, the exact memory's growth, and the single-interval calls the memories' own tests use.  The
   memories' arithmetic is in kernel.c, the sum of exponentials' construction in soe.c. */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core.h"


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
    memcpy(copy->u, m->u, (size_t)m->size * sizeof(double));   /* the buffers may have swapped places */
    memcpy(copy->backup, m->backup, (size_t)m->size * sizeof(double));
    copy->marked = m->marked;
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
    if (m->summed == c)
        m->summed = NULL;   /* the slot's coefficients change */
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

ExactMemory *exact_memory_copy(const ExactMemory *e)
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
FOSUSP_API double *fosusp_fast_memory_vector(Memory *m)
{
    m->summed = NULL;   /* the caller may write into it */
    return m->u;
}
FOSUSP_API int fosusp_fast_memory_cached_lengths(const Memory *m) { return m->slots; }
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
