/*
 * ISO 8608 random road on a uniform grid (see iso8608_grid.h).  Every quantity is computed with the same
 * double operations in the same order as fosusp_fmu/roads/iso8608_ou.py, so the values are its bits:
 *
 *   Gq = 16e-6 * 4^k,  a = (2 pi) (0.011 u),  g = ((2 pi) 0.1) sqrt(Gq u),  var = (q g^2) / (2 a),
 *   decay = exp(-a dt),  kick_sd = sqrt(var * -expm1((-2 a) dt)),  dt = the grid spacing,
 *   x_0 = x0(0) (0, or sqrt(var) z with z the first normal of SeedSequence(seed) child 1),
 *   x_j = decay x_{j-1} + kick_sd z_j,  z_j the j-th normal of child 0 (z_0 drawn and unused).
 */
#include <math.h>
#include <stdio.h>

#include "iso8608_grid.h"

#define ROAD_PI 3.141592653589793

static double gq(int road_class) { return 16e-6 * pow(4.0, (double)road_class); }
static double decay_rate(double speed) { return 2.0 * ROAD_PI * (0.011 * speed); }

double iso8608_variance(int road_class, double speed, int convention)
{
    double q = convention == CONVENTION_ISO ? 0.5 : 1.0;
    double g = 2.0 * ROAD_PI * 0.1 * sqrt(gq(road_class) * speed);
    return q * pow(g, 2.0) / (2.0 * decay_rate(speed));
}

int iso8608_grid_start(iso8608_grid_t *grid, int road_class, double speed, int convention, uint64_t seed,
                       int start, double spacing, char *error, int error_size)
{
    if (road_class < 0 || road_class >= ROAD_CLASS_COUNT) {
        snprintf(error, (size_t)error_size, "road_class = %d is not allowed; allowed: 0 (A), 1 (B), 2 (C), 3 (D), "
                 "4 (E), 5 (F), 6 (G), 7 (H)", road_class);
        return -1;
    }
    if (!(isfinite(speed) && speed > 0.0)) {
        snprintf(error, (size_t)error_size, "speed = %.17g is not allowed; the vehicle speed must be a finite number "
                 "> 0 [m/s]", speed);
        return -1;
    }
    if (convention != CONVENTION_UNIT && convention != CONVENTION_ISO) {
        snprintf(error, (size_t)error_size, "convention = %d is not allowed; allowed: 0 (unit), 1 (iso)", convention);
        return -1;
    }
    if (start != START_ZERO && start != START_STATIONARY) {
        snprintf(error, (size_t)error_size, "start = %d is not allowed; allowed: 0 (zero), 1 (stationary)", start);
        return -1;
    }
    if (!(isfinite(spacing) && spacing > 0.0)) {
        snprintf(error, (size_t)error_size, "spacing = %.17g is not allowed; the grid spacing must be a finite "
                 "number > 0 [s]", spacing);
        return -1;
    }
    double a = decay_rate(speed), var = iso8608_variance(road_class, speed, convention);
    pcg64_from_seed_sequence(&grid->increments, seed, 0);
    grid->decay = exp(-a * spacing);
    grid->kick_sd = sqrt(var * -expm1(-2.0 * a * spacing));
    grid->x_init = 0.0;
    if (start == START_STATIONARY) {
        pcg64_t initial;
        pcg64_from_seed_sequence(&initial, seed, 1);
        grid->x_init = sqrt(var) * pcg64_standard_normal(&initial);
    }
    grid->state = 0.0;
    grid->count = 0;
    return 0;
}

double iso8608_grid_next(iso8608_grid_t *grid)
{
    double kick = grid->kick_sd * pcg64_standard_normal(&grid->increments);
    grid->state = grid->count == 0 ? grid->x_init : grid->decay * grid->state + kick;
    grid->count++;
    return grid->state;
}
