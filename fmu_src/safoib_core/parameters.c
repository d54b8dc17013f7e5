/* The model core's variable tables and their checks (model.h): every parameter's range and message, the
   outputs, the road input's checks, and the messages' number formatting (the same digits as Python's repr,
   whatever the host's locale). */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core.h"

#ifndef FOSUSP_SOURCE_DIGEST
#error "compile with -DFOSUSP_SOURCE_DIGEST=\"<SHA-256 of the core's sources>\"" (the loader checks it)
#endif

/* digest of the sources this library was compiled from (safoib_core.kernel refuses any other) */
FOSUSP_API const char *fosusp_source_digest(void) { return FOSUSP_SOURCE_DIGEST; }
FOSUSP_API const char *fosusp_version(void) { return MODEL_VERSION; }


/* A Real parameter's allowed text is its range written out ("low <= name <= high (finite)", the bounds
   as %.10g writes them); the tests check each against its bounds. */
#define REAL(name, unit, text, start, low, high, low_open, allowed) \
    { name, unit, text, FOSUSP_REAL, start, low, high, low_open, 0, allowed, NULL }
#define CHOICE(name, text, start, high, choices) \
    { name, "", text, FOSUSP_INTEGER, start, 0.0, high, 0, 0, choices, choices }

static const FosuspParameter parameters[PARAMETER_COUNT] = {
    REAL("m1", "kg", "sprung (body) mass", 320.0, 1e-3, 1e6, 0, "0.001 <= m1 <= 1000000 (finite)"),
    REAL("m2", "kg", "unsprung (wheel) mass", 45.0, 1e-3, 1e6, 0, "0.001 <= m2 <= 1000000 (finite)"),
    REAL("k1", "N/m", "suspension spring stiffness", 22000.0, 0.0, 1e9, 0, "0 <= k1 <= 1000000000 (finite)"),
    REAL("kt", "N/m", "tyre stiffness", 190000.0, 0.0, 1e9, 1, "0 < kt <= 1000000000 (finite)"),
    REAL("c", "N.s/m", "suspension damping coefficient", 1500.0, 0.0, 1e7, 0, "0 <= c <= 10000000 (finite)"),
    /* 1 < mu <= 2; within 1e-6 of 1 the kernel of order mu - 1 cannot be represented to tolerance */
    REAL("mu", "1", "Caputo order of the fractional inerter (2 = ordinary inerter)", 1.7, 1.0 + 1e-6, 2.0, 0,
         "1.000001 <= mu <= 2 (finite)"),
    REAL("lambda_max", "1", "large inertance-to-sprung-mass ratio, b_max = lambda_max m1", 0.1, 0.0, 10.0, 0,
         "0 <= lambda_max <= 10 (finite)"),
    REAL("lambda_min", "1", "small inertance-to-sprung-mass ratio, b_min = lambda_min m1", 0.0, 0.0, 10.0, 0,
         "0 <= lambda_min <= 10 (finite)"),
    CHOICE("control", "1 = acceleration-velocity switch (AVS), 0 = passive (b = b_max)", 1, 1,
           "0 (passive) or 1 (AVS)"),
    REAL("valve_time_constant", "s", "time constant of the valve: the inertance follows the AVS command as a "
         "first-order lag (0 = ideal switch; real valves 0.005-0.02 s)", 0.0, 0.0, 10.0, 0,
         "0 <= valve_time_constant <= 10 (finite)"),
    REAL("internal_step", "s", "largest internal integration step; each communication step is cut into equal "
         "substeps no longer than this", 5e-4, 1e-6, 0.01, 0, "1e-06 <= internal_step <= 0.01 (finite)"),
    CHOICE("fractional_memory", "0 = fast sum-of-exponentials memory, 1 = exact full history", 0, 1,
           "0 (fast) or 1 (exact)"),
    REAL("memory_tolerance", "1", "relative accuracy of the fast memory (its exponentials cover the past from "
         "internal_step/64 to memory_horizon ago; younger intervals are integrated exactly)", 1e-10, 1e-14, 1e-3, 0,
         "1e-14 <= memory_tolerance <= 0.001 (finite)"),
    REAL("memory_horizon", "s", "longest past the fast memory represents to memory_tolerance; older history "
         "fades slowly", 3600.0, 1.0, 1e7, 0, "1 <= memory_horizon <= 10000000 (finite)"),
};


static const FosuspOutput outputs[OUTPUT_COUNT] = {
    {"body_acceleration", "m/s2", "sprung-mass acceleration x1'' (a change of x0 acts through the inerter's "
     "implicit weight; fully at mu = 2)", FOSUSP_REAL, 0, 1},
    {"suspension_deflection", "m", "suspension dynamic deflection x1 - x2", FOSUSP_REAL, 0, 0},
    {"wheel_dynamic_load", "N", "wheel dynamic load kt (x2 - x0), from the input as last set", FOSUSP_REAL, 0, 1},
    {"x1", "m", "body displacement from static equilibrium", FOSUSP_REAL, 0, 0},
    {"x2", "m", "wheel displacement from static equilibrium", FOSUSP_REAL, 0, 0},
    {"v1", "m/s", "body velocity", FOSUSP_REAL, 0, 0},
    {"v2", "m/s", "wheel velocity", FOSUSP_REAL, 0, 0},
    {"relative_velocity", "m/s", "relative velocity vr = v1 - v2", FOSUSP_REAL, 0, 0},
    {"relative_acceleration", "m/s2", "relative acceleration ar = x1'' - x2''", FOSUSP_REAL, 0, 1},
    {"inerter_force", "N", "inerter force F = b D^mu xr", FOSUSP_REAL, 0, 1},
    {"inertance", "kg", "inertance b the valve currently provides, always in [b_min, b_max] (the equivalent "
     "inertance while sliding)", FOSUSP_REAL, 0, 0},
    {"inertance_command", "kg", "inertance the valve is told to provide: b_max, b_min, or the equivalent "
     "inertance while sliding (equal to inertance for the ideal valve; with valve_time_constant > 0 the command "
     "inertance follows)", FOSUSP_REAL, 0, 0},
    {"inertance_state", "", "1 while the valve is commanded to b_max, 0 otherwise (b_min or sliding)",
     FOSUSP_INTEGER, 1, 0},
    {"valve_sliding", "", "1 while the AVS law is in its sliding regime (equivalent inertance between b_min and "
     "b_max)", FOSUSP_INTEGER, 1, 0},
    {"switch_count", "", "number of valve events since the start: a switch between b_max and b_min, or "
     "entering the sliding regime", FOSUSP_INTEGER, 1, 0},
};

/* snprintf of a number with '.' as decimal point whatever the host's locale */
static void core_format_number(char *out, size_t size, const char *format, int precision, double value)
{
    snprintf(out, size, format, precision, value);
    for (char *c = out; *c; c++)
        if (*c == ',')
            *c = '.';
}

/* value as Python's repr writes a float: the shortest digits that read back, fixed notation for decimal
   exponents -4..15 (with ".0" for whole numbers), otherwise d.ddde+XX; Integer-valued choices as integers */
void core_repr(double value, char *out, size_t size)
{
    if (isnan(value)) {
        snprintf(out, size, "nan");
        return;
    }
    if (isinf(value)) {
        snprintf(out, size, value > 0 ? "inf" : "-inf");
        return;
    }
    char scientific[40];
    for (int p = 1; p <= 17; p++) {
        snprintf(scientific, sizeof scientific, "%.*e", p - 1, value);
        if (strtod(scientific, NULL) == value)
            break;
    }
    /* split "-d.ddde+XX" into sign, digits and exponent */
    const char *c = scientific;
    int negative = *c == '-';
    if (negative)
        c++;
    char digits[20];
    int n = 0;
    for (; *c && *c != 'e'; c++)
        if (*c >= '0' && *c <= '9')
            digits[n++] = *c;
    digits[n] = '\0';
    int exponent = atoi(c + 1);
    char body[40];
    if (exponent >= -4 && exponent < 16) {
        char *b = body;
        if (exponent < 0) {
            b += sprintf(b, "0.");
            for (int k = 0; k < -exponent - 1; k++)
                *b++ = '0';
            b += sprintf(b, "%s", digits);
        } else {
            for (int k = 0; k <= exponent; k++)
                *b++ = k < n ? digits[k] : '0';
            *b++ = '.';
            if (n > exponent + 1)
                b += sprintf(b, "%s", digits + exponent + 1);
            else
                *b++ = '0';
        }
        *b = '\0';
    } else {
        snprintf(body, sizeof body, "%c%s%se%c%02d", digits[0], n > 1 ? "." : "", n > 1 ? digits + 1 : "",
                 exponent < 0 ? '-' : '+', abs(exponent));
    }
    snprintf(out, size, "%s%s", negative ? "-" : "", body);
}

void core_say(char *message, size_t size, const char *format, ...)
{
    if (message == NULL || size == 0)
        return;
    va_list args;
    va_start(args, format);
    vsnprintf(message, size, format, args);
    va_end(args);
}

/* model.h's constant is the parameter table's size (a negative array size stops the build otherwise) */
typedef char parameter_count_matches_the_table[PARAMETER_COUNT == FOSUSP_PARAMETER_COUNT ? 1 : -1];

FOSUSP_API int fosusp_parameter_count(void) { return PARAMETER_COUNT; }
FOSUSP_API double fosusp_max_road_input(void) { return MAX_ROAD_INPUT; }
FOSUSP_API int fosusp_output_count(void) { return OUTPUT_COUNT; }
FOSUSP_API int fosusp_real_output_count(void) { return REAL_OUTPUT_COUNT; }

FOSUSP_API const FosuspParameter *fosusp_parameter(int i)
{
    return i >= 0 && i < PARAMETER_COUNT ? &parameters[i] : NULL;
}

FOSUSP_API const FosuspOutput *fosusp_output(int i) { return i >= 0 && i < OUTPUT_COUNT ? &outputs[i] : NULL; }

/* --- validation ---------------------------------------------------------------------------------- */

FOSUSP_API int fosusp_check_parameter(int i, double value, char *message, size_t size)
{
    const FosuspParameter *p = fosusp_parameter(i);
    if (p == NULL) {
        core_say(message, size, "parameter index %d is not one of 0..%d", i, PARAMETER_COUNT - 1);
        return FOSUSP_REFUSED;
    }
    int ok = isfinite(value) && !(value < p->low || (p->low_open && value == p->low)) &&
             !(value > p->high || (p->high_open && value == p->high));
    if (p->type == FOSUSP_INTEGER)
        ok = ok && value == floor(value);
    if (ok)
        return FOSUSP_OK;
    char shown[40];
    if (p->type == FOSUSP_INTEGER && isfinite(value) && value == floor(value) && fabs(value) < 1e15)
        snprintf(shown, sizeof shown, "%lld", (long long)value);
    else
        core_repr(value, shown, sizeof shown);
    core_say(message, size, "%s = %s is not allowed; allowed: %s", p->name, shown, p->allowed);
    return FOSUSP_REFUSED;
}

/* Upper bound of the undamped natural frequencies without inerter [rad/s] (trace of M^-1 K). */
static double fastest_mode(const double *v)
{
    return sqrt(v[P_K1] / v[P_M1] + (v[P_K1] + v[P_KT]) / v[P_M2]);
}

FOSUSP_API int fosusp_check_parameters(const double *v, char *message, size_t size)
{
    for (int i = 0; i < PARAMETER_COUNT; i++)
        if (fosusp_check_parameter(i, v[i], message, size) != FOSUSP_OK)
            return FOSUSP_REFUSED;
    if (v[P_LAMBDA_MIN] > v[P_LAMBDA_MAX]) {
        char low[40], high[40];
        core_repr(v[P_LAMBDA_MIN], low, sizeof low);
        core_repr(v[P_LAMBDA_MAX], high, sizeof high);
        core_say(message, size, "lambda_min = %s exceeds lambda_max = %s; allowed: 0 <= lambda_min <= lambda_max", low,
            high);
        return FOSUSP_REFUSED;
    }
    double omega = fastest_mode(v);
    if (v[P_CONTROL] == 1.0 && omega * v[P_INTERNAL_STEP] > 1.0) {
        /* the switched scheme is measured to inject energy once omega h exceeds about 2 */
        char step[40], mode[32], bound[32];
        core_repr(v[P_INTERNAL_STEP], step, sizeof step);
        core_format_number(mode, sizeof mode, "%.*g", 6, omega);
        core_format_number(bound, sizeof bound, "%.*g", 6, 1.0 / omega);
        core_say(message, size, "internal_step = %s s is not allowed with control = 1 (AVS) for these masses and "
            "stiffnesses: their fastest mode, %s rad/s, needs internal_step <= %s s; allowed: internal_step <= "
            "1 / sqrt(k1/m1 + (k1 + kt)/m2)", step, mode, bound);
        return FOSUSP_REFUSED;
    }
    return FOSUSP_OK;
}

FOSUSP_API int fosusp_check_input(double x0, char *message, size_t size)
{
    if (fabs(x0) <= MAX_ROAD_INPUT)   /* NaN-safe */
        return FOSUSP_OK;
    char shown[40];
    core_repr(x0, shown, sizeof shown);
    if (!isfinite(x0))
        core_say(message, size, "road input x0 = %s is not allowed; it must be a finite number [m]", shown);
    else
        core_say(message, size, "road input x0 = %s is not allowed; allowed: |x0| <= %g m", shown, MAX_ROAD_INPUT);
    return FOSUSP_REFUSED;
}

FOSUSP_API int fosusp_check_slope(double slope, char *message, size_t size)
{
    if (isfinite(slope))
        return FOSUSP_OK;
    char shown[40];
    core_repr(slope, shown, sizeof shown);
    core_say(message, size, "the derivative of the road input x0 = %s m/s is not allowed; it must be a finite number",
        shown);
    return FOSUSP_REFUSED;
}
