/* What the FMI 2.0 and the FMI 3.0 glues of the native FMUs share (glue_common.c): the value references of the
   core's tables, the log categories, the outputs before initialisation and the FMU state as the core's
   serialised bytes.  Nothing here depends on an FMI version: the glues convert their own types and statuses.

   Value references follow the core's tables, as the pythonfmu FMU registers its variables: the parameters
   0..P-1 in table order, the input x0 at P, the outputs P+1..P+O in table order (the Real ones first). */
#ifndef FOSUSP_GLUE_COMMON_H
#define FOSUSP_GLUE_COMMON_H

#include <stddef.h>

#include "glue_constants.h"   /* the phases and log categories, generated from fmu_src/fmi2_glue_table.py */
#include "model.h"

/* what a value reference names */
enum { KIND_PARAMETER, KIND_INPUT, KIND_OUTPUT, KIND_UNKNOWN };

/* The kind of vr and its index in its table (the parameter's or the output's; 0 for the input). */
int glue_kind_of(unsigned vr, int *index);
/* The variable's name ("?" for a reference that names none). */
const char *glue_name_of(unsigned vr);
/* FOSUSP_REAL or FOSUSP_INTEGER; -1 for a reference that names no variable. */
int glue_type_of(unsigned vr);
/* The last value reference of the core's tables (P + O). */
unsigned glue_last_reference(void);

/* The category of a status (0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal: the same values in FMI 2.0 and
   3.0); CATEGORY_LIST (glue_constants.h) names the declared ones for messages. */
const char *glue_category(int status);
/* 1 when name is one of the declared categories. */
int glue_known_category(const char *name);

/* The outputs of model with the input x0 into reals and integers (table order); when model is NULL (before
   initialisation) those of the model at rest at start_time with the parameters as set so far.  0 (the core's
   message written) while those are not a valid set: outputs of other parameters would be wrong values. */
int glue_outputs(const double *parameters, const FosuspModel *model, double start_time, double x0, double *reals,
                 int *integers, char *message, size_t size);

/* The serialised state (fosusp_state_save) in a new buffer of *size bytes; NULL when memory runs out. */
unsigned char *glue_state_bytes(const double *parameters, const FosuspModel *model, double x0, double slope,
                                double start_time, int phase, size_t *size);
/* Read a serialised state (fosusp_state_restore) and check that its phase fits its content.  FOSUSP_OK with every
   output written (*model new, or NULL before initialisation: the caller owns it); otherwise nothing is written
   and message says why: FOSUSP_REFUSED for a state the core refuses or whose phase does not fit, FOSUSP_NO_MEMORY. */
int glue_state_read(const unsigned char *bytes, size_t size, double *parameters, FosuspModel **model, double *x0,
                    double *slope, double *start_time, int *phase, char *message, size_t msize);

#endif
