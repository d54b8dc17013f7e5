/*
 * A measured road profile driven at constant speed: the C form of fosusp_fmu/roads/road_profile.py
 * (reading the CSV and linear interpolation in distance), giving its numbers bit for bit.
 */
#ifndef FOSUSP_ROAD_PROFILE_H
#define FOSUSP_ROAD_PROFILE_H

#include "numpy_random.h"   /* ROAD_API */

typedef struct {
    double *distance, *elevation;   /* points [m], distance strictly increasing */
    int count;                      /* at least 2 */
} road_profile_t;

/* Read a profile CSV file: one "distance,elevation" point per line in metres, distance strictly
 * increasing, an optional non-numeric header on line 1, blank lines allowed, at least 2 points.  0 on
 * success, else -1 with a message in error naming the file, the line and what is allowed. */
ROAD_API int road_profile_read(road_profile_t *profile, const char *path, char *error, int error_size);
ROAD_API void road_profile_free(road_profile_t *profile);

/* Time [s] to drive the whole profile at speed [m/s]. */
ROAD_API double road_profile_duration(const road_profile_t *profile, double speed);

/* x0(t) [m]: the elevation at distance d_0 + speed t, linearly interpolated (numpy.interp's formula),
 * NaN when t is beyond the profile's duration (relative tolerance 1e-12, as the pythonfmu road FMU). */
ROAD_API double road_profile_elevation(const road_profile_t *profile, double speed, double t);

#endif
