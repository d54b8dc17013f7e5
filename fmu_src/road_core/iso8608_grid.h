/*
 * The ISO 8608 random road on a uniform time grid, exactly sampled as an Ornstein-Uhlenbeck process: the
 * C form of fosusp_fmu/roads/iso8608_ou.py's GridStream, giving its numbers bit for bit (the model, the
 * conventions and the sampling are described there and in docs/model.md).
 */
#ifndef FOSUSP_ISO8608_GRID_H
#define FOSUSP_ISO8608_GRID_H
#include <stdint.h>

#include "numpy_random.h"

enum { ROAD_CLASS_COUNT = 8 };       /* ISO 8608 classes A .. H as 0 .. 7 */
enum { CONVENTION_UNIT = 0, CONVENTION_ISO = 1 };   /* white-noise intensity q = 1 or 1/2 */
enum { START_ZERO = 0, START_STATIONARY = 1 };      /* x0(0) = 0 or drawn from the stationary law */

typedef struct {
    pcg64_t increments;  /* the normals driving the intervals (SeedSequence(seed) child 0) */
    double decay;        /* e^{-a spacing} */
    double kick_sd;      /* sqrt(var (1 - e^{-2 a spacing})) */
    double x_init;       /* x0(0) */
    double state;        /* the last value handed out */
    uint64_t count;      /* values handed out so far (index of the next one) */
} iso8608_grid_t;

/* Start the stream of x0(j spacing), j = 0, 1, ..., of the road of class road_class (0 = A .. 7 = H) at
 * speed [m/s] with convention, seed and start; 0 on success, else -1 with a message in error (naming the
 * refused value and what is allowed; error_size bytes at most). */
ROAD_API int iso8608_grid_start(iso8608_grid_t *grid, int road_class, double speed, int convention, uint64_t seed,
                                int start, double spacing, char *error, int error_size);

/* The next value x0(count spacing) [m]. */
ROAD_API double iso8608_grid_next(iso8608_grid_t *grid);

/* Stationary variance q g^2 / (2 a) [m^2] of the road (the same double as ISO8608Process.variance). */
ROAD_API double iso8608_variance(int road_class, double speed, int convention);

#endif
