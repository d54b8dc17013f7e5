/* What the model core's files share (parameters.c, memory.c, model.c, state.c): the parameter indices, the
   model's record, the messages' formatting and the memories' management.  Internal to the core: the
   packagings use model.h only.  The functions exported here beside model.h's serve the Python binding's
   tests of the internals (safoib_core.kernel, fractional_memory). */
#ifndef FOSUSP_CORE_H
#define FOSUSP_CORE_H

#include <stddef.h>

#include "kernel.h"
#include "model.h"

#define MODEL_VERSION "0.3.0"

/* the parameters, in the order of the table (parameters.c) */
enum { P_M1, P_M2, P_K1, P_KT, P_C, P_MU, P_LAMBDA_MAX, P_LAMBDA_MIN, P_CONTROL, P_VALVE_TIME_CONSTANT,
       P_INTERNAL_STEP, P_FRACTIONAL_MEMORY, P_MEMORY_TOLERANCE, P_MEMORY_HORIZON, PARAMETER_COUNT };
enum { OUTPUT_COUNT = FOSUSP_OUTPUT_COUNT, REAL_OUTPUT_COUNT = FOSUSP_REAL_OUTPUT_COUNT };

/* the fast memory's exponentials cover distances from internal_step / MEMORY_RANGE_DIVISOR on; the
   intervals younger than that are integrated exactly, so shorter substeps need no smaller range */
#define MEMORY_RANGE_DIVISOR 64.0
/* largest |x0| [m] accepted as road input; beyond it the tyre force overflows long before physics ends */
#define MAX_ROAD_INPUT 1e3
/* most substeps one communication step may take */
#define MAX_SUBSTEPS 10000000LL

struct FosuspModel {
    double parameters[PARAMETER_COUNT];
    Car car;
    Memory *memory;          /* fast memory (or NULL) */
    ExactMemory *exact;      /* exact memory (or NULL); neither for mu = 2 */
};

/* the record's dynamic state, in the order the serialised state writes it and fosusp_model_state_values
   gives it */
#define CAR_DOUBLES(X) X(time) X(x1) X(x2) X(v1) X(v2) X(a1) X(a2) X(frac) X(x0) X(x0_previous) \
    X(previous_duration) X(b) X(command)
#define CAR_DOUBLE_COUNT 13

/* parameters.c: value as Python's repr writes a float (whatever the locale); a formatted message (NULL or
   size 0: none) */
void core_repr(double value, char *out, size_t size);
void core_say(char *message, size_t size, const char *format, ...);

/* model.c: forget the step plan (the next step plans its substeps and takes their coefficients afresh) */
void model_forget_plan(Car *car);

/* memory.c */
FOSUSP_API Memory *fosusp_fast_memory_new(double alpha, double tau_min, double tau_max, double tolerance);
FOSUSP_API void fosusp_fast_memory_free(Memory *m);
FOSUSP_API Memory *fosusp_fast_memory_copy(const Memory *m);
/* point the memory at the coefficients of substeps of length dt (those of a cached length within
   FOSUSP_SAME_STEP of it, else computed into the next slot) */
FOSUSP_API const Coefficients *fosusp_memory_use(Memory *m, double dt);
FOSUSP_API ExactMemory *fosusp_exact_memory_new(double alpha);
FOSUSP_API void fosusp_exact_memory_free(ExactMemory *e);
/* room for n more intervals; FOSUSP_NO_MEMORY (nothing changed) when it cannot be had */
FOSUSP_API int fosusp_exact_memory_reserve(ExactMemory *e, long long n);
ExactMemory *exact_memory_copy(const ExactMemory *e);
/* the memories one interval at a time, for their tests and benchmarks */
FOSUSP_API void fosusp_newest_weights(double alpha, double dt, double *out);
FOSUSP_API double fosusp_fast_memory_history(Memory *m, double dt);
FOSUSP_API void fosusp_fast_memory_push(Memory *m, double dt, double start, double end);
FOSUSP_API int fosusp_fast_memory_kernel(const Memory *m, const double **rates, const double **weights);
FOSUSP_API double *fosusp_fast_memory_vector(Memory *m);
FOSUSP_API long long fosusp_exact_memory_steps(const ExactMemory *e);
FOSUSP_API double fosusp_exact_memory_history(const ExactMemory *e, double dt);
FOSUSP_API int fosusp_exact_memory_push(ExactMemory *e, double dt, double start, double end);
FOSUSP_API int fosusp_exact_memory_append(ExactMemory *e, long long n, const double *lengths, const double *sigma,
                                          const double *kappa);

/* model.c, parameters.c: the binding's access to the records and constants */
FOSUSP_API const char *fosusp_source_digest(void);
FOSUSP_API double fosusp_max_road_input(void);
/* (a1, a2, F) just after a jump of the input to x0 or of the inertance to b, the jump of ar weighted by weight */
FOSUSP_API void fosusp_model_right_limit(const FosuspModel *model, double x0, double b, double weight, double *out);
/* the fast memory's recent intervals and cached substep lengths (0 without a fast memory) */
FOSUSP_API int fosusp_model_recent_intervals(const FosuspModel *model);
FOSUSP_API int fosusp_fast_memory_cached_lengths(const Memory *m);

#endif
