/*
 * Runs the model core's own library (the pythonfmu FMU's resources/<...>/safoib_core/_kernel.so or
 * _kernel.dll) through its C API, model.h, with no FMI and no Python: for tests/test_core_host.py, which
 * builds it for Linux and for Windows (zig cc -target x86_64-windows-gnu, run under Wine) and compares.
 *
 * Usage:  core_host LIBRARY STEP [NAME=VALUE ...] < ROAD
 *   LIBRARY     path of the core's shared library (loaded with dlopen, or LoadLibrary on Windows)
 *   STEP        communication step [s], as a double's 16 hex digits (see below)
 *   NAME=VALUE  a parameter of the core's table and its value (16 hex digits); the others keep their start
 *   ROAD        on stdin, one line per communication point k = 0..N: "X0_POINT X0_HELD", x0(t_k) and the
 *               value held over [t_k, t_k + STEP]; the last line has X0_POINT alone (no step follows)
 *
 * Every double in and out is written as the 16 hex digits of its IEEE 754 bit pattern, so that neither
 * platform's strtod nor printf can touch a bit: any difference in the outputs is the core's (its libm).
 * Timing as fosusp_fmu.fmu_runner.FmuSession.run: at t_k the outputs are read with x0 = x0(t_k), then the
 * model steps STEP with X0_HELD.
 *
 * Output on stdout: "VERSION v", "NAMES name...", then per point "DATA k real... integer..." (the Real
 * outputs in hex, the Integer ones in decimal, in the core's table order), then "DONE".
 * Exit status: 0 success, 2 usage, load or input error, 3 the core refused the parameters or a step (its
 * message on stderr).
 */
#ifndef _WIN32
#define _POSIX_C_SOURCE 200809L
#endif
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FOSUSP_API
#include "model.h"

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol_of(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol_of(void *lib, const char *name) { return dlsym(lib, name); }
#endif

#define MAX_VALUES 64

typedef int (*CountFn)(void);
typedef const FosuspParameter *(*ParameterFn)(int);
typedef const FosuspOutput *(*OutputFn)(int);
typedef const char *(*VersionFn)(void);
typedef FosuspModel *(*NewFn)(const double *, double, char *, size_t);
typedef void (*FreeFn)(FosuspModel *);
typedef int (*StepFn)(FosuspModel *, double, double, char *, size_t);
typedef void (*OutputsFn)(const FosuspModel *, double, double *, int *);

static void *symbol(void *lib, const char *name)
{
    void *f = symbol_of(lib, name);
    if (f == NULL) {
        fprintf(stderr, "core_host: the library has no %s\n", name);
        exit(2);
    }
    return f;
}

/* 16 hex digits (the bit pattern of a double) into *value; 0 when text is not that */
static int parse_hex(const char *text, double *value)
{
    uint64_t bits = 0;
    int i;
    for (i = 0; i < 16; i++) {
        char ch = text[i];
        int digit = ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
        if (digit < 0)
            return 0;
        bits = (bits << 4) | (uint64_t)digit;
    }
    if (text[16] != '\0' && text[16] != ' ' && text[16] != '\n' && text[16] != '\r')
        return 0;
    memcpy(value, &bits, sizeof bits);
    return 1;
}

static void print_hex(double value)
{
    static const char digits[] = "0123456789abcdef";
    char text[17];
    uint64_t bits;
    int i;
    memcpy(&bits, &value, sizeof bits);
    for (i = 15; i >= 0; i--) {
        text[i] = digits[bits & 15u];
        bits >>= 4;
    }
    text[16] = '\0';
    printf(" %s", text);
}

int main(int argc, char **argv)
{
    char message[FOSUSP_MESSAGE_SIZE], line[128];
    double parameters[MAX_VALUES], reals[MAX_VALUES], step, x0_point, x0_held;
    int integers[MAX_VALUES], n_parameters, n_outputs, n_reals, i, j;
    long k;
    void *lib;
    FosuspModel *model;

    if (argc < 3) {
        fprintf(stderr, "usage: %s LIBRARY STEP [NAME=VALUE ...] < ROAD (doubles as 16 hex digits)\n", argv[0]);
        return 2;
    }
    lib = open_library(argv[1]);
    if (lib == NULL) {
        fprintf(stderr, "core_host: cannot load %s\n", argv[1]);
        return 2;
    }
    CountFn parameter_count = (CountFn)symbol(lib, "fosusp_parameter_count");
    ParameterFn parameter = (ParameterFn)symbol(lib, "fosusp_parameter");
    CountFn output_count = (CountFn)symbol(lib, "fosusp_output_count");
    CountFn real_output_count = (CountFn)symbol(lib, "fosusp_real_output_count");
    OutputFn output = (OutputFn)symbol(lib, "fosusp_output");
    VersionFn version = (VersionFn)symbol(lib, "fosusp_version");
    NewFn model_new = (NewFn)symbol(lib, "fosusp_model_new");
    FreeFn model_free = (FreeFn)symbol(lib, "fosusp_model_free");
    StepFn model_step = (StepFn)symbol(lib, "fosusp_model_step");
    OutputsFn model_outputs = (OutputsFn)symbol(lib, "fosusp_model_outputs");

    n_parameters = parameter_count();
    n_outputs = output_count();
    n_reals = real_output_count();
    if (n_parameters > MAX_VALUES || n_outputs > MAX_VALUES) {
        fprintf(stderr, "core_host: %d parameters and %d outputs; at most %d each\n", n_parameters, n_outputs,
                MAX_VALUES);
        return 2;
    }
    if (!parse_hex(argv[2], &step)) {
        fprintf(stderr, "core_host: STEP %s is not 16 hex digits\n", argv[2]);
        return 2;
    }
    for (j = 0; j < n_parameters; j++)
        parameters[j] = parameter(j)->start;
    for (i = 3; i < argc; i++) {
        const char *equals = strchr(argv[i], '=');
        size_t length = equals != NULL ? (size_t)(equals - argv[i]) : 0;
        for (j = 0; j < n_parameters; j++)
            if (length == strlen(parameter(j)->name) && strncmp(argv[i], parameter(j)->name, length) == 0)
                break;
        if (equals == NULL || j == n_parameters || !parse_hex(equals + 1, &parameters[j])) {
            fprintf(stderr, "core_host: %s is not NAME=VALUE with a parameter of the core and 16 hex digits\n",
                    argv[i]);
            return 2;
        }
    }

    model = model_new(parameters, 0.0, message, sizeof message);
    if (model == NULL) {
        fprintf(stderr, "core_host: parameters refused: %s\n", message);
        return 3;
    }
    printf("VERSION %s\nNAMES", version());
    for (j = 0; j < n_outputs; j++)
        printf(" %s", output(j)->name);
    printf("\n");
    for (k = 0; fgets(line, sizeof line, stdin) != NULL; k++) {
        int last = strlen(line) <= 18;     /* X0_POINT alone: 16 digits and the line's end */
        if (!parse_hex(line, &x0_point) || (!last && !parse_hex(line + 17, &x0_held))) {
            fprintf(stderr, "core_host: road line %ld is not \"X0_POINT X0_HELD\" in hex: %s", k, line);
            return 2;
        }
        model_outputs(model, x0_point, reals, integers);
        printf("DATA %ld", k);
        for (j = 0; j < n_reals; j++)
            print_hex(reals[j]);
        for (j = 0; j < n_outputs - n_reals; j++)
            printf(" %d", integers[j]);
        printf("\n");
        if (last)
            break;
        if (model_step(model, x0_held, step, message, sizeof message) != FOSUSP_OK) {
            fprintf(stderr, "core_host: step %ld refused: %s\n", k, message);
            return 3;
        }
    }
    model_free(model);
    printf("DONE\n");
    return 0;
}
