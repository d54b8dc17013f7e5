/* The SA-FOIB quarter-car model core: everything an FMU of the model needs at run time.

   One implementation in C, packaged twice: the pythonfmu FMU calls it through ctypes (safoib_core), the
   native FMU links it.  The parameter and output tables here are the one description of the model's
   variables; the build generates each packaging's declarations and modelDescription.xml from them.
   Every function is reentrant (no global state); the library needs libc and libm only.

   Messages are plain text (no printf escaping; the FMI glue escapes them for its logger). */
#ifndef FOSUSP_MODEL_H
#define FOSUSP_MODEL_H

#include <stddef.h>

#ifdef _WIN32
#define FOSUSP_API __declspec(dllexport)
#else
#define FOSUSP_API __attribute__((visibility("default")))
#endif

/* room for any message of the core (longer ones are cut) */
#define FOSUSP_MESSAGE_SIZE 1024

enum { FOSUSP_REAL = 0, FOSUSP_INTEGER = 1 };

/* status of the model functions */
enum {
    FOSUSP_OK = 0,
    FOSUSP_REFUSED = 1,    /* a value the model does not accept: nothing changed, the message says which */
    FOSUSP_DIVERGED = 2,   /* the step would make the state non-finite: undone, the message says where */
    FOSUSP_NO_MEMORY = 3   /* an allocation failed: nothing changed */
};

/* One parameter (causality parameter, variability fixed), in the order of the table. */
typedef struct {
    const char *name;
    const char *unit;          /* "" for Integer parameters */
    const char *description;   /* what it means, ending with "; allowed: ..." */
    int type;                  /* FOSUSP_REAL or FOSUSP_INTEGER */
    double start;
} FosuspParameter;

/* One output, Real ones first, then Integer ones, in the order of the table. */
typedef struct {
    const char *name;
    const char *unit;          /* "" for Integer outputs */
    const char *description;
    int type;                  /* FOSUSP_REAL or FOSUSP_INTEGER */
    int discrete;              /* variability: 1 discrete, 0 continuous */
    int feedthrough;           /* depends directly on the input x0 (ModelStructure dependencies) */
} FosuspOutput;

FOSUSP_API int fosusp_parameter_count(void);
FOSUSP_API const FosuspParameter *fosusp_parameter(int i);     /* NULL outside 0..count-1 */
FOSUSP_API int fosusp_output_count(void);
FOSUSP_API int fosusp_real_output_count(void);                 /* the first ones of the table */
FOSUSP_API const FosuspOutput *fosusp_output(int i);           /* NULL outside 0..count-1 */
FOSUSP_API const char *fosusp_version(void);                   /* the model's version, e.g. "0.3.0" */

/* Check one parameter value alone against its range (not the cross-limits between parameters).
   FOSUSP_OK or FOSUSP_REFUSED with "name = value is not allowed; allowed: ..." in message. */
FOSUSP_API int fosusp_check_parameter(int i, double value, char *message, size_t size);

typedef struct FosuspModel FosuspModel;

/* A model at rest at start_time, zero history, from parameter values in table order (Integer ones as
   whole doubles).  Validates every value and the cross-limits; on refusal returns NULL and writes the
   message naming the value and what is allowed (also NULL with a message when memory runs out). */
FOSUSP_API FosuspModel *fosusp_model_new(const double *parameters, double start_time, char *message,
                                         size_t size);
FOSUSP_API void fosusp_model_free(FosuspModel *model);
/* An independent copy (FMU get state); NULL when memory runs out. */
FOSUSP_API FosuspModel *fosusp_model_copy(const FosuspModel *model);
FOSUSP_API double fosusp_model_time(const FosuspModel *model);

/* Advance by duration seconds with the road input x0 [m] held.  Any positive finite duration is taken
   (cut into the fewest equal substeps no longer than internal_step).  FOSUSP_OK; FOSUSP_REFUSED for a
   non-finite or out-of-range x0 or a duration that is not positive and finite (state unchanged);
   FOSUSP_DIVERGED (state unchanged); FOSUSP_NO_MEMORY (exact memory only; state unchanged). */
FOSUSP_API int fosusp_model_step(FosuspModel *model, double x0, double duration, char *message, size_t size);

/* Outputs at the current state with the road input x0 as set now: the Real outputs into reals and the
   Integer ones into integers, in table order. */
FOSUSP_API void fosusp_model_outputs(const FosuspModel *model, double x0, double *reals, int *integers);

/* The serialised FMU state, shared by every packaging and platform of the same version: a header with
   the version and byte order, the parameters, the input as set, the glue's phase (an integer the FMI
   glue gives meaning to), the model's dynamic state (absent when model is NULL: before initialisation)
   and a checksum.  fosusp_state_size gives the bytes fosusp_state_save writes. */
FOSUSP_API size_t fosusp_state_size(const FosuspModel *model);
FOSUSP_API int fosusp_state_save(const double *parameters, const FosuspModel *model, double x0, int phase,
                                 unsigned char *buffer, size_t size);
/* Read a state: its parameters (into parameters, table order), input and phase, and the model (NULL in
   *model when the state has none).  FOSUSP_OK, or FOSUSP_REFUSED with a message for a buffer that is
   truncated, altered, of another version or byte order, or holds values the model refuses. */
FOSUSP_API int fosusp_state_restore(const unsigned char *buffer, size_t size, double *parameters,
                                    FosuspModel **model, double *x0, int *phase, char *message, size_t msize);

#endif
