/*
 * A measured road profile (see road_profile.h): reading its CSV with the rules of
 * fosusp_fmu/roads/road_profile.py's read_profile_csv (numbers in plain ASCII decimal notation read with
 * strtod, the correctly rounded conversion Python's float() makes too; fields are not quoted) and sampling it as profile_elevation does.
 */
#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "road_profile.h"

static const char *ALLOWED = "each line must be 'distance,elevation' with two finite numbers in metres";

/* 1 when text is in plain ASCII decimal notation, [+-]digits[.digits][e[+-]digits] (or .digits), as the
 * harness's number parser takes it (no hexadecimal, inf, nan or digit separators); *nonzero_digit says whether
 * its mantissa has a digit other than 0. */
static int plain_decimal(const char *text, int *nonzero_digit)
{
    const char *c = text;
    int digits = 0;
    *nonzero_digit = 0;
    if (*c == '+' || *c == '-')
        c++;
    for (; isdigit((unsigned char)*c); c++, digits++)
        *nonzero_digit |= *c != '0';
    if (*c == '.')
        for (c++; isdigit((unsigned char)*c); c++, digits++)
            *nonzero_digit |= *c != '0';
    if (digits == 0)
        return 0;
    if (*c == 'e' || *c == 'E') {
        c++;
        if (*c == '+' || *c == '-')
            c++;
        if (!isdigit((unsigned char)*c))
            return 0;
        while (isdigit((unsigned char)*c))
            c++;
    }
    return *c == '\0';
}

/* The number in [begin, end) (surrounding blanks allowed), or 0 when it is not one number in plain decimal
 * notation whose value is 0 or a normal double (the harness refuses overflow and underflow alike). */
static int parse_number(const char *begin, const char *end, double *value)
{
    char text[128];
    int nonzero;
    while (begin < end && isspace((unsigned char)*begin))
        begin++;
    while (end > begin && isspace((unsigned char)end[-1]))
        end--;
    if (end == begin || end - begin >= (long)sizeof text)
        return 0;
    memcpy(text, begin, (size_t)(end - begin));
    text[end - begin] = '\0';
    if (!plain_decimal(text, &nonzero))
        return 0;
    *value = strtod(text, NULL);
    return !(fabs(*value) > DBL_MAX) && !(fabs(*value) < DBL_MIN && (*value != 0.0 || nonzero));
}

/* One line (without its end-of-line characters): 1 a point, 0 blank or header, -1 refused.  The checks
 * come in read_profile_csv's order: numbers, then the field count, then finiteness. */
static int parse_line(char *row, int number, const char *path, double point[2], char *error, int error_size)
{
    int fields = 1, blank = 1, numeric = 1, finite = 1;
    const char *cell = row;
    for (const char *c = row; *c; c++) {
        if (*c == ',')
            fields++;
        else if (!isspace((unsigned char)*c))
            blank = 0;
    }
    if (blank)
        return 0;
    for (int i = 0; i < fields; i++) {
        const char *end = strchr(cell, ',');
        double value;
        end = end ? end : cell + strlen(cell);
        if (!parse_number(cell, end, &value)) {
            numeric = 0;
        } else {
            finite = finite && isfinite(value);
            if (i < 2)
                point[i] = value;
        }
        cell = end + 1;
    }
    if (!numeric) {
        if (number == 1)
            return 0;   /* header */
        snprintf(error, (size_t)error_size, "%s, line %d: non-numeric value in '%s'; %s (only line 1 may be a header)",
                 path, number, row, ALLOWED);
        return -1;
    }
    if (fields != 2) {
        snprintf(error, (size_t)error_size, "%s, line %d: %d field(s) in '%s'; %s", path, number, fields, row, ALLOWED);
        return -1;
    }
    if (!finite) {
        snprintf(error, (size_t)error_size, "%s, line %d: non-finite value in '%s'; %s", path, number, row, ALLOWED);
        return -1;
    }
    return 1;
}

int road_profile_read(road_profile_t *profile, const char *path, char *error, int error_size)
{
    FILE *file = fopen(path, "rb");
    char row[4096];
    int number = 0, capacity = 0;
    profile->distance = profile->elevation = NULL;
    profile->count = 0;
    if (file == NULL) {
        snprintf(error, (size_t)error_size, "%s: cannot be opened", path);
        return -1;
    }
    while (fgets(row, sizeof row, file) != NULL) {
        double point[2];
        number++;
        row[strcspn(row, "\r\n")] = '\0';
        int kind = parse_line(row, number, path, point, error, error_size);
        if (kind < 0)
            goto refused;
        if (kind == 0)
            continue;
        int n = profile->count;
        if (n > 0 && !(point[0] > profile->distance[n - 1])) {
            snprintf(error, (size_t)error_size, "%s, line %d: distance %.17g does not exceed the previous %.17g; "
                     "distances must be strictly increasing", path, number, point[0], profile->distance[n - 1]);
            goto refused;
        }
        if (n == capacity) {
            capacity = capacity ? 2 * capacity : 256;
            double *d = realloc(profile->distance, (size_t)capacity * sizeof *d);
            double *e = d ? realloc(profile->elevation, (size_t)capacity * sizeof *e) : NULL;
            if (d) profile->distance = d;
            if (e) profile->elevation = e;
            if (!d || !e) {
                snprintf(error, (size_t)error_size, "%s: out of memory at line %d", path, number);
                goto refused;
            }
        }
        profile->distance[n] = point[0];
        profile->elevation[n] = point[1];
        profile->count = n + 1;
    }
    fclose(file);
    if (profile->count < 2) {
        snprintf(error, (size_t)error_size, "%s: %d data point(s); a profile needs at least 2 lines of "
                 "'distance,elevation'", path, profile->count);
        road_profile_free(profile);
        return -1;
    }
    return 0;
refused:
    fclose(file);
    road_profile_free(profile);
    return -1;
}

void road_profile_free(road_profile_t *profile)
{
    free(profile->distance);
    free(profile->elevation);
    profile->distance = profile->elevation = NULL;
    profile->count = 0;
}

double road_profile_duration(const road_profile_t *profile, double speed)
{
    return (profile->distance[profile->count - 1] - profile->distance[0]) / speed;
}

double road_profile_elevation(const road_profile_t *p, double speed, double t)
{
    if (t > road_profile_duration(p, speed) * (1.0 + 1e-12))
        return NAN;
    double x = p->distance[0] + speed * t;
    const double *xp = p->distance, *fp = p->elevation;
    int n = p->count;
    if (x < xp[0])
        return fp[0];
    if (x >= xp[n - 1])
        return fp[n - 1];
    int low = 0, high = n - 1;          /* xp[low] <= x < xp[high] */
    while (high - low > 1) {
        int mid = low + (high - low) / 2;
        if (xp[mid] <= x)
            low = mid;
        else
            high = mid;
    }
    if (xp[low] == x)
        return fp[low];
    double slope = (fp[low + 1] - fp[low]) / (xp[low + 1] - xp[low]);
    double value = slope * (x - xp[low]) + fp[low];
    if (isnan(value)) {                 /* an infinite slope: numpy.interp tries the other end */
        value = slope * (x - xp[low + 1]) + fp[low + 1];
        if (isnan(value) && fp[low] == fp[low + 1])
            value = fp[low];
    }
    return value;
}
