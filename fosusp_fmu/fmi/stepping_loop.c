/* The harness's stepping loop over a road record, in C: the same FMI calls, in the same order and with the
 * same values, as the Python loop of fosusp_fmu/fmi/stepping.py, without the interpreter's cost per call.
 *
 * The harness loads this library with ctypes and passes the FMI functions of the instance fmpy loaded
 * (their addresses in the FMU's shared library), so the FMU is still driven through its FMI functions only.
 * One call of fosusp_advance runs the grid points k = begin .. end - 1 of a record of n steps of length h:
 *
 *     at t_k:  fmi2SetReal(x0 = points[k]); fmi2GetReal(the Real outputs into row k);
 *              fmi2GetInteger(the Integer outputs into row k; only if there are any)
 *     then, if k < n:  fmi2SetReal(x0 = held[k]); fmi2DoStep(t_k = k h, h, fmi2True)
 *
 * and returns to the harness, which reports progress and checks for Ctrl-C between two calls.  The
 * status codes of the calls of one group are OR-ed, as the Python loop does; a result above fmi2Warning
 * stops the call, with the grid point and the group (FOSUSP_AT_POINT or FOSUSP_AT_STEP) recorded, so the
 * harness raises the same error, quoting what the FMU logged.
 */
#include <stddef.h>

#include "fmi2FunctionTypes.h"

#if defined(_WIN32)
#define FOSUSP_EXPORT __declspec(dllexport)
#else
#define FOSUSP_EXPORT __attribute__((visibility("default")))
#endif

#ifndef FOSUSP_SOURCE_DIGEST
#error "FOSUSP_SOURCE_DIGEST must be defined: the SHA-256 of this file, which the loader compares"
#endif

/* which group of calls failed */
#define FOSUSP_AT_POINT 0 /* setting x0(t_k) or reading the outputs at t_k */
#define FOSUSP_AT_STEP 1  /* setting the held value or fmi2DoStep from t_k */

/* One run: the instance, its FMI functions and the buffers (laid out as the Python loop's). */
typedef struct {
    fmi2Component component;
    fmi2SetRealTYPE *set_real;
    fmi2GetRealTYPE *get_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2DoStepTYPE *do_step;
    fmi2ValueReference x0;              /* value reference of the input x0 */
    const fmi2Real *points;             /* n + 1 values x0(t_k), set when the outputs at t_k are read */
    const fmi2Real *held;               /* n values held over [t_k, t_k + h] */
    size_t n;                           /* number of steps */
    fmi2Real step;                      /* h [s] */
    const fmi2ValueReference *real_vrs; /* Real outputs read at every point */
    size_t n_reals;
    fmi2Real *reals;                    /* (n + 1) x n_reals, row k at t_k (a valid pointer even if n_reals = 0) */
    const fmi2ValueReference *int_vrs;  /* Integer outputs (n_ints may be 0) */
    size_t n_ints;
    fmi2Integer *ints;                  /* (n + 1) x n_ints */
} fosusp_run;

/* The digest of the source this library was built from (the loader refuses a library of other sources). */
FOSUSP_EXPORT const char *fosusp_source_digest(void) { return FOSUSP_SOURCE_DIGEST; }

/* Run the points begin .. end - 1 (end <= n + 1).  Returns the OR-ed status of the group that failed
 * (> fmi2Warning), with *failed_point = k and *failed_group its group, or fmi2OK (0) when every group
 * returned fmi2OK or fmi2Warning. */
FOSUSP_EXPORT int fosusp_advance(const fosusp_run *run, size_t begin, size_t end, size_t *failed_point,
                                 int *failed_group) {
    size_t k;
    for (k = begin; k < end; k++) {
        fmi2Real value = run->points[k];
        int status = (int)run->set_real(run->component, &run->x0, 1, &value);
        status |= (int)run->get_real(run->component, run->real_vrs, run->n_reals, run->reals + k * run->n_reals);
        if (run->n_ints > 0)
            status |= (int)run->get_integer(run->component, run->int_vrs, run->n_ints, run->ints + k * run->n_ints);
        if (status > fmi2Warning) {
            *failed_point = k;
            *failed_group = FOSUSP_AT_POINT;
            return status;
        }
        if (k == run->n)
            break;
        value = run->held[k];
        status = (int)run->set_real(run->component, &run->x0, 1, &value);
        status |= (int)run->do_step(run->component, (fmi2Real)k * run->step, run->step, fmi2True);
        if (status > fmi2Warning) {
            *failed_point = k;
            *failed_group = FOSUSP_AT_STEP;
            return status;
        }
    }
    return fmi2OK;
}
