/* The pieces the FMI 2.0 and FMI 3.0 glues share (declared and explained in glue_common.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glue_common.h"

int glue_kind_of(unsigned vr, int *index)
{
    const unsigned n_parameters = FOSUSP_PARAMETER_COUNT;
    if (vr < n_parameters) {
        *index = (int)vr;
        return KIND_PARAMETER;
    }
    if (vr == n_parameters) {
        *index = 0;
        return KIND_INPUT;
    }
    if (vr <= glue_last_reference()) {
        *index = (int)(vr - n_parameters - 1);
        return KIND_OUTPUT;
    }
    *index = -1;
    return KIND_UNKNOWN;
}

const char *glue_name_of(unsigned vr)
{
    int i;
    switch (glue_kind_of(vr, &i)) {
    case KIND_PARAMETER: return fosusp_parameter(i)->name;
    case KIND_INPUT: return "x0";
    case KIND_OUTPUT: return fosusp_output(i)->name;
    default: return "?";
    }
}

int glue_type_of(unsigned vr)
{
    int i;
    switch (glue_kind_of(vr, &i)) {
    case KIND_PARAMETER: return fosusp_parameter(i)->type;
    case KIND_INPUT: return FOSUSP_REAL;
    case KIND_OUTPUT: return i < FOSUSP_REAL_OUTPUT_COUNT ? FOSUSP_REAL : FOSUSP_INTEGER;   /* Real ones first */
    default: return -1;
    }
}

unsigned glue_last_reference(void)
{
    return (unsigned)(FOSUSP_PARAMETER_COUNT + FOSUSP_OUTPUT_COUNT);
}

const char *glue_category(int status)
{
    return STATUS_CATEGORIES[status >= 0 && status <= 4 ? status : 4];
}

int glue_known_category(const char *name)
{
    size_t m;
    for (m = 0; name != NULL && m < N_CATEGORIES; m++)
        if (strcmp(name, CATEGORIES[m]) == 0)
            return 1;
    return 0;
}

/* --- the variables of an instance ------------------------------------------------------------- */

int glue_variables_new(GlueVariables *vars)
{
    int n_outputs = fosusp_output_count(), n_reals = fosusp_real_output_count();
    memset(vars, 0, sizeof *vars);
    vars->parameters = malloc((size_t)fosusp_parameter_count() * sizeof *vars->parameters);
    vars->reals = malloc((size_t)(n_reals + 1) * sizeof *vars->reals);
    vars->integers = malloc((size_t)(n_outputs - n_reals + 1) * sizeof *vars->integers);
    if (vars->parameters == NULL || vars->reals == NULL || vars->integers == NULL) {
        glue_variables_free(vars);
        return 0;
    }
    glue_variables_reset(vars);
    return 1;
}

void glue_variables_reset(GlueVariables *vars)
{
    int i;
    for (i = 0; i < fosusp_parameter_count(); i++)
        vars->parameters[i] = fosusp_parameter(i)->start;
    fosusp_model_free(vars->model);
    vars->model = NULL;
    vars->x0 = 0.0;
    vars->slope = NAN;
    vars->start_time = 0.0;
    vars->outputs_current = 0;
}

void glue_variables_free(GlueVariables *vars)
{
    fosusp_model_free(vars->model);
    free(vars->parameters);
    free(vars->reals);
    free(vars->integers);
    memset(vars, 0, sizeof *vars);
}

/* the reference after the core's tables: time, where a version declares it */
static unsigned time_reference(void)
{
    return glue_last_reference() + 1;
}

int glue_check_references(const char *function, const unsigned vr[], size_t nvr, const void *values, int type,
                          const char *type_name, const GlueNames *names, int with_time, char *message, size_t size)
{
    size_t k;
    unsigned last = with_time ? time_reference() : glue_last_reference();
    if (nvr > 0 && (vr == NULL || values == NULL)) {
        snprintf(message, size, "%s called with %s = NULL for %lu value reference(s)", function,
                 vr == NULL ? names->references : names->values, (unsigned long)nvr);
        return 0;
    }
    for (k = 0; k < nvr; k++) {
        int is_time = with_time && vr[k] == time_reference();
        int t = is_time ? FOSUSP_REAL : glue_type_of(vr[k]);
        if (t < 0) {
            snprintf(message, size, "%s: value reference %u is not a variable of this FMU (valid: 0..%u, see "
                     "modelDescription.xml)", function, vr[k], last);
            return 0;
        }
        if (t != type) {
            snprintf(message, size, "%s: value reference %u (%s) is %s, not %s", function, vr[k],
                     is_time ? "time" : glue_name_of(vr[k]), names->types[t], type_name);
            return 0;
        }
    }
    return 1;
}

/* the outputs of the present state and input (see glue_get) */
static int update_outputs(GlueVariables *vars, char *message, size_t size)
{
    FosuspModel *at_rest = NULL;
    const FosuspModel *model = vars->model;
    if (vars->outputs_current)
        return 1;
    if (model == NULL) {
        at_rest = fosusp_model_new(vars->parameters, vars->start_time, message, size);
        if (at_rest == NULL)
            return 0;
        model = at_rest;
    }
    fosusp_model_outputs(model, vars->x0, vars->reals, vars->integers);
    fosusp_model_free(at_rest);
    vars->outputs_current = 1;
    return 1;
}

static double value_of(const GlueVariables *vars, unsigned vr)
{
    int i, n_reals = FOSUSP_REAL_OUTPUT_COUNT;
    switch (glue_kind_of(vr, &i)) {
    case KIND_PARAMETER: return vars->parameters[i];
    case KIND_INPUT: return vars->x0;
    case KIND_OUTPUT: return i < n_reals ? vars->reals[i] : (double)vars->integers[i - n_reals];
    default: return vars->model != NULL ? fosusp_model_time(vars->model) : vars->start_time;   /* time */
    }
}

int glue_get(GlueVariables *vars, const char *function, const unsigned vr[], size_t nvr, double *reals,
             int *integers, char *message, size_t size)
{
    size_t k;
    int i, outputs = 0;
    char reason[FOSUSP_MESSAGE_SIZE];
    for (k = 0; k < nvr; k++)
        outputs |= glue_kind_of(vr[k], &i) == KIND_OUTPUT;
    if (outputs && !update_outputs(vars, reason, sizeof reason)) {
        snprintf(message, size, "%s: the outputs cannot be computed from the parameters set so far: %s", function,
                 reason);
        return 0;
    }
    for (k = 0; k < nvr; k++) {
        if (reals != NULL)
            reals[k] = value_of(vars, vr[k]);
        else
            integers[k] = (int)value_of(vars, vr[k]);
    }
    return 1;
}

int glue_set(GlueVariables *vars, const char *function, int initialised, const unsigned vr[], size_t nvr,
             const double *reals, const int *integers, char *message, size_t size)
{
    size_t k;
    int i;
    char reason[FOSUSP_MESSAGE_SIZE];
    for (k = 0; k < nvr; k++) {
        double value = reals != NULL ? reals[k] : (double)integers[k];
        switch (glue_kind_of(vr[k], &i)) {
        case KIND_PARAMETER:
            if (initialised) {
                snprintf(message, size, "%s: parameter %s is fixed; it cannot be set after initialisation "
                         "(attempted value %.17g)", function, fosusp_parameter(i)->name, value);
                return 0;
            }
            if (fosusp_check_parameter(i, value, reason, sizeof reason) != FOSUSP_OK) {
                snprintf(message, size, "parameter refused: %s", reason);
                return 0;
            }
            break;
        case KIND_INPUT:
            if (!isfinite(value)) {
                fosusp_check_input(value, reason, sizeof reason);
                snprintf(message, size, "%s refused: %s", function, reason);
                return 0;
            }
            break;
        case KIND_OUTPUT:
            snprintf(message, size, "%s: %s is an output; only parameters and the input x0 can be set", function,
                     fosusp_output(i)->name);
            return 0;
        default:
            snprintf(message, size, "%s: time (value reference %u) is the independent variable; it cannot be set "
                     "(the master gives it to the initialisation and to every step)", function, vr[k]);
            return 0;
        }
    }
    for (k = 0; k < nvr; k++) {
        double value = reals != NULL ? reals[k] : (double)integers[k];
        if (glue_kind_of(vr[k], &i) == KIND_PARAMETER)
            vars->parameters[i] = value;
        else
            vars->x0 = value;
    }
    if (nvr > 0)
        vars->outputs_current = 0;
    return 1;
}

int glue_check_experiment(const char *function, double start_time, int stop_time_defined, double stop_time,
                          char *message, size_t size)
{
    if (!isfinite(start_time)) {
        snprintf(message, size, "%s: startTime = %g is not a finite number", function, start_time);
        return 0;
    }
    if (stop_time_defined && !(stop_time >= start_time)) {
        snprintf(message, size, "%s: stopTime = %.17g is before startTime = %.17g", function, stop_time,
                 start_time);
        return 0;
    }
    return 1;
}

int glue_step(GlueVariables *vars, double current_time, double step, char *message, size_t size)
{
    int status = fosusp_model_align_time(vars->model, current_time, message, size);
    if (status == FOSUSP_OK && isnan(vars->slope))
        status = fosusp_model_step(vars->model, vars->x0, step, message, size);
    else if (status == FOSUSP_OK)
        status = fosusp_model_step_linear(vars->model, vars->x0, vars->slope, step, message, size);
    if (status == FOSUSP_OK) {
        vars->slope = NAN;   /* a derivative is given for one step */
        vars->outputs_current = 0;
    }
    return status;
}

/* --- the FMU state ------------------------------------------------------------------------------ */

int glue_save(const GlueVariables *vars, int phase, GlueSavedState **saved)
{
    GlueSavedState *target = *saved != NULL ? *saved : calloc(1, sizeof *target);
    size_t n = fosusp_state_size(vars->model);
    unsigned char *bytes = target != NULL ? malloc(n) : NULL;
    if (bytes == NULL || fosusp_state_save(vars->parameters, vars->model, vars->x0, vars->slope, vars->start_time,
                                           phase, bytes, n) != FOSUSP_OK) {
        free(bytes);
        if (target != *saved)
            free(target);
        return 0;
    }
    free(target->bytes);   /* a state given back is overwritten */
    target->bytes = bytes;
    target->size = n;
    *saved = target;
    return 1;
}

GlueSavedState *glue_saved_copy(const unsigned char *bytes, size_t size)
{
    GlueSavedState *saved = calloc(1, sizeof *saved);
    if (saved != NULL)
        saved->bytes = malloc(size > 0 ? size : 1);
    if (saved == NULL || saved->bytes == NULL) {
        free(saved);
        return NULL;
    }
    memcpy(saved->bytes, bytes, size);
    saved->size = size;
    return saved;
}

void glue_saved_free(GlueSavedState *saved)
{
    if (saved != NULL)
        free(saved->bytes);
    free(saved);
}

int glue_restore(GlueVariables *vars, const unsigned char *bytes, size_t size, int apply, int *phase,
                 char *message, size_t msize)
{
    int n = fosusp_parameter_count(), status, read_phase;
    double *read = malloc((size_t)n * sizeof *read), read_x0, read_slope, read_start;
    FosuspModel *read_model = NULL;
    if (read == NULL) {
        snprintf(message, msize, "out of memory");
        return FOSUSP_NO_MEMORY;
    }
    status = fosusp_state_restore(bytes, size, read, &read_model, &read_x0, &read_slope, &read_start, &read_phase,
                                  message, msize);
    if (status == FOSUSP_OK && ((read_phase == PHASE_NOT_INITIALISED) != (read_model == NULL) || read_phase < 0
                                || read_phase > PHASE_TERMINATED)) {
        snprintf(message, msize, "its phase %d does not fit its content", read_phase);
        status = FOSUSP_REFUSED;
    }
    if (status == FOSUSP_OK && apply) {
        memcpy(vars->parameters, read, (size_t)n * sizeof *read);
        fosusp_model_free(vars->model);
        vars->model = read_model;
        read_model = NULL;
        vars->x0 = read_x0;
        vars->slope = read_slope;
        vars->start_time = read_start;
        vars->outputs_current = 0;
        *phase = read_phase;
    }
    fosusp_model_free(read_model);
    free(read);
    return status;
}
