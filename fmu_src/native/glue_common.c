/* The pieces the FMI 2.0 and FMI 3.0 glues share (declared and explained in glue_common.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glue_common.h"

int glue_kind_of(unsigned vr, int *index)
{
    unsigned n_parameters = (unsigned)fosusp_parameter_count();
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
    case KIND_OUTPUT: return fosusp_output(i)->type;
    default: return -1;
    }
}

unsigned glue_last_reference(void)
{
    return (unsigned)(fosusp_parameter_count() + fosusp_output_count());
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

int glue_outputs(const double *parameters, const FosuspModel *model, double start_time, double x0, double *reals,
                 int *integers, char *message, size_t size)
{
    FosuspModel *at_rest = NULL;
    if (model == NULL) {
        at_rest = fosusp_model_new(parameters, start_time, message, size);
        if (at_rest == NULL)
            return 0;
        model = at_rest;
    }
    fosusp_model_outputs(model, x0, reals, integers);
    fosusp_model_free(at_rest);
    return 1;
}

unsigned char *glue_state_bytes(const double *parameters, const FosuspModel *model, double x0, double slope,
                                double start_time, int phase, size_t *size)
{
    size_t n = fosusp_state_size(model);
    unsigned char *bytes = malloc(n);
    if (bytes == NULL)
        return NULL;
    if (fosusp_state_save(parameters, model, x0, slope, start_time, phase, bytes, n) != FOSUSP_OK) {
        free(bytes);
        return NULL;
    }
    *size = n;
    return bytes;
}

int glue_state_read(const unsigned char *bytes, size_t size, double *parameters, FosuspModel **model, double *x0,
                    double *slope, double *start_time, int *phase, char *message, size_t msize)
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
        fosusp_model_free(read_model);
        status = FOSUSP_REFUSED;
    }
    if (status == FOSUSP_OK) {
        memcpy(parameters, read, (size_t)n * sizeof *read);
        *model = read_model;
        *x0 = read_x0;
        *slope = read_slope;
        *start_time = read_start;
        *phase = read_phase;
    }
    free(read);
    return status;
}
