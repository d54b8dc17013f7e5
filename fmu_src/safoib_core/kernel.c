/* Time stepping of the SA-FOIB quarter car: the compiled kernel behind safoib_core.quarter_car.

   The physics, the scheme and the valve are documented in quarter_car.py and fractional_memory.py;
   this file is their one implementation.  Python owns every buffer: the state record below, the
   fractional memory's arrays and the coefficients that depend on the substep length, which it
   computes (and caches) and hands over by pointer.  A call advances a whole communication step, so
   the FMU's doStep costs one foreign call.

   Equations (masses from static equilibrium):
       m1 a1 + c vr + k1 xr + F = 0
       m2 a2 - c vr - k1 xr - F + kt (x2 - x0) = 0,      xr = x1 - x2, vr = xr', ar = a1 - a2
       F = b I^(2-mu) ar                                 (mu = 2: F = b ar)
   Trapezoidal rule (Newmark average acceleration); at a new node I^(2-mu) ar = w_end ar_new + known,
   where known holds the newest interval's start value (weight w_start) and the history.

   Built with IEEE arithmetic (no fast-math): results do not depend on the compiler's freedom. */

#include <math.h>
#include <string.h>

enum { MODE_MIN = 0, MODE_MAX = 1, MODE_SLIDING = 2 };
enum { VALVE_PASSIVE = 0, VALVE_IDEAL = 1, VALVE_LAGGED = 2 };
enum { STEP_OK = 0, STEP_DIVERGED = 1, STEP_HISTORY_FAILED = 2 };

/* history callbacks of the exact (full-history) memory, which lives in Python */
typedef int (*history_fn)(double dt, double *out);          /* I^beta of the committed past at t + dt */
typedef int (*push_fn)(double dt, double start, double end); /* commit one interval */

typedef struct {
    /* parameters */
    double m1, m2, c, k1, kt, b_max, b_min;
    int valve;               /* VALVE_* */
    /* coefficients of the current substep length (set by Python for each length) */
    double w_start, w_end;   /* exact weights of the newest interval's start and end values */
    double w_node;           /* w_end of the substep that ended at the current node (for outputs) */
    double valve_decay;      /* exp(-dt / valve_time_constant) (lagged valve) */
    int soe_size;            /* number of exponentials of the fast memory (0: none) */
    const double *soe_decay, *soe_p, *soe_q, *soe_wdecay;  /* exp(-s dt), interval weights, w exp(-s dt) */
    double *soe_u;           /* the fast memory's history vector */
    double *soe_backup;      /* scratch of soe_size values (undoing a diverged step) */
    history_fn history;      /* exact memory (NULL: fast memory or none) */
    push_fn push;
    /* state */
    double time, x1, x2, v1, v2, a1, a2, frac, x0, dt;
    double stair, stair_before, stair_start, stair_length;   /* the held input's last change */
    int mode;
    double b, command;
    long long switch_count, transitions;
    /* where a diverged step went (for the error message) */
    double failed_time, failed_x1, failed_x2;
    /* the call's arguments (fields, not parameters: a foreign call with no conversions is the cheapest) */
    double input_x0;         /* fosusp_advance: road input held over the step */
    long long substeps;      /* fosusp_advance: number of substeps */
    double substep;          /* fosusp_advance: their length */
    double duration;         /* fosusp_advance: the communication step (substeps * substep up to rounding) */
    double output_x0;        /* fosusp_outputs: road input as set when the outputs are read */
} Car;

#ifndef FOSUSP_KERNEL_SOURCE
#error "compile with -DFOSUSP_KERNEL_SOURCE=\"<SHA-256 of this file>\"" (the loader checks it)
#endif

/* digest of the source this library was compiled from (kernel.py refuses any other) */
const char *fosusp_kernel_source(void) { return FOSUSP_KERNEL_SOURCE; }

/* Fast memory: contribution of the committed past to I^beta at the end of the next substep,
   sum_i w_i exp(-s_i dt) u_i. */
double fosusp_soe_history(int n, const double *wdecay, const double *u)
{
    double history = 0.0;
    for (int i = 0; i < n; i++)
        history += wdecay[i] * u[i];
    return history;
}

/* Fast memory: commit an interval on which g goes linearly from start to end,
   u_i <- exp(-s_i dt) u_i + p_i start + q_i end. */
void fosusp_soe_push(int n, const double *decay, const double *p, const double *q, double *u,
                     double start, double end)
{
    for (int i = 0; i < n; i++)
        u[i] = decay[i] * u[i] + p[i] * start + q[i] * end;
}

static double reduced_mass(const Car *car) { return car->m1 * car->m2 / (car->m1 + car->m2); }

/* Accelerations (a1, a2, F) just after a jump of the input to x0 or of the inertance to b: the node
   equation with F = b (frac + weight (ar_new - ar_node)).  With no jump these are the node values. */
void fosusp_right_limit(const Car *car, double x0, double b, double weight, double *out)
{
    double reduced = reduced_mass(car);
    double fs = car->c * (car->v1 - car->v2) + car->k1 * (car->x1 - car->x2);
    double ft = car->kt * (car->x2 - x0);
    double base = car->frac - weight * (car->a1 - car->a2);
    double ar = (ft * reduced / car->m2 - fs - b * base) / (reduced + b * weight);
    double force = b * (base + weight * ar);
    double a1 = -(fs + force) / car->m1;
    out[0] = a1;
    out[1] = a1 - ar;
    out[2] = force;
}

/* Accelerations (a1, a2, F) with the relative motion rigid (ar = 0, the valve sliding). */
static void sliding_limit(const Car *car, double x0, double *out)
{
    double fs = car->c * (car->v1 - car->v2) + car->k1 * (car->x1 - car->x2);
    double a = -car->kt * (car->x2 - x0) / (car->m1 + car->m2);
    out[0] = a;
    out[1] = a;
    out[2] = -fs - car->m1 * a;
}

/* The road the valve senses, since_change seconds after the input last changed: the held staircase
   rebuilt through the middle of each jump with the slope of the last stair, for as long as that stair
   lasted, then back to the held value over as long again (see QuarterCar.sensed_road). */
static double sensed_road(const Car *car, double since_change)
{
    double length = car->stair_length;
    if (length <= 0.0)
        return car->stair;
    double jump = car->stair - car->stair_before;
    double ratio = since_change / length;
    if (ratio <= 1.0)
        return car->stair + jump * (ratio - 0.5);
    double rest = 2.0 - ratio;
    return car->stair + 0.5 * jump * (rest > 0.0 ? rest : 0.0);
}

static void change_mode(Car *car, int mode)
{
    if (mode == car->mode)
        return;
    if (mode == MODE_SLIDING || car->mode != MODE_SLIDING)
        car->switch_count += 1;   /* an event: a direct switch or entering the sliding regime */
    car->transitions += 1;
    car->mode = mode;
}

/* Decide the valve at a substep start on the sensed road x0s: the inertance at the start (*b) and at
   the end (*b_end) of the substep; returns 1 when the relative motion is rigid (sliding regime). */
static int select_valve(Car *car, double x0s, double *b, double *b_end)
{
    double vr = car->v1 - car->v2;
    if (car->valve == VALVE_IDEAL) {
        /* Filippov reading: the sign of ar(b) is that of numerator - b base, for each candidate */
        double tyre = car->kt * car->m1 / (car->m1 + car->m2);
        double numerator = tyre * (car->x2 - x0s) - car->c * vr - car->k1 * (car->x1 - car->x2);
        double base = car->frac - car->w_end * (car->a1 - car->a2);
        int max_ok = (numerator - car->b_max * base) * vr >= 0.0;
        int min_ok = (numerator - car->b_min * base) * vr < 0.0;
        int mode;
        if (max_ok && min_ok)
            mode = car->mode != MODE_SLIDING ? car->mode : MODE_MAX;
        else if (max_ok || min_ok)
            mode = max_ok ? MODE_MAX : MODE_MIN;
        else
            mode = MODE_SLIDING;
        change_mode(car, mode);
        if (mode == MODE_SLIDING) {
            car->command = numerator / base;   /* the equivalent inertance that keeps ar = 0 */
            *b = *b_end = car->command;
            return 1;
        }
        car->command = mode == MODE_MAX ? car->b_max : car->b_min;
        *b = *b_end = car->command;
        return 0;
    }
    /* lagged valve: the command from the accelerations at the start, b relaxes towards it */
    double ar;
    if (x0s == car->x0) {
        ar = car->a1 - car->a2;
    } else {
        double limit[3];
        fosusp_right_limit(car, x0s, car->b, car->w_end, limit);
        ar = limit[0] - limit[1];
    }
    change_mode(car, ar * vr >= 0.0 ? MODE_MAX : MODE_MIN);
    car->command = car->mode == MODE_MAX ? car->b_max : car->b_min;
    *b = car->b;
    *b_end = car->command + (car->b - car->command) * car->valve_decay;
    return 0;
}

static int finite_state(const Car *car)
{
    return isfinite(car->x1 + car->x2 + car->v1 + car->v2 + car->a1 + car->a2 + car->frac);
}

/* One substep of length dt with the input held at x0; since_change: time from the input's last change
   to the substep start.  Returns STEP_OK or STEP_HISTORY_FAILED. */
static int substep(Car *car, double x0, double dt, double since_change)
{
    double b = car->b, b_end = car->b;
    int rigid = 0;
    double start[3];
    if (car->valve != VALVE_PASSIVE)
        rigid = select_valve(car, sensed_road(car, since_change), &b, &b_end);
    if (rigid)
        sliding_limit(car, x0, start);
    else if (x0 != car->x0 || b != car->b)
        fosusp_right_limit(car, x0, b, car->w_end, start);
    else {
        start[0] = car->a1;
        start[1] = car->a2;
    }
    double a1 = start[0], a2 = start[1];
    double ar_start = a1 - a2;
    double known = car->w_start * ar_start;
    if (car->soe_size) {
        known += fosusp_soe_history(car->soe_size, car->soe_wdecay, car->soe_u);
    } else if (car->history) {
        double history;
        if (car->history(dt, &history))
            return STEP_HISTORY_FAILED;
        known += history;
    }
    double m1 = car->m1, m2 = car->m2, c = car->c, k1 = car->k1, kt = car->kt;
    double half = 0.5 * dt, quarter = 0.25 * dt * dt;
    /* predictors: x_new = xs + quarter a_new, v_new = vs + half a_new */
    double v1 = car->v1, v2 = car->v2;
    double vs1 = v1 + half * a1, vs2 = v2 + half * a2;
    double xs1 = car->x1 + dt * v1 + quarter * a1;
    double xs2 = car->x2 + dt * v2 + quarter * a2;
    double n1, n2, frac;
    if (rigid) {
        /* sliding valve: ar = 0 over the substep, the car moves as one mass on the tyre spring */
        n1 = n2 = -kt * (xs2 - x0) / (m1 + m2 + quarter * kt);
        frac = known;
    } else {
        double fs = c * (vs1 - vs2) + k1 * (xs1 - xs2) + b_end * known;
        double r2 = fs - kt * (xs2 - x0);
        double sigma = half * c + quarter * k1 + b_end * car->w_end;
        double s11 = m1 + sigma, s22 = m2 + sigma + quarter * kt;
        double det = s11 * s22 - sigma * sigma;
        n1 = (sigma * r2 - s22 * fs) / det;
        n2 = (s11 * r2 - sigma * fs) / det;
        frac = car->w_end * (n1 - n2) + known;
    }
    car->x1 = xs1 + quarter * n1;
    car->x2 = xs2 + quarter * n2;
    car->v1 = vs1 + half * n1;
    car->v2 = vs2 + half * n2;
    car->a1 = n1;
    car->a2 = n2;
    car->frac = frac;
    car->x0 = x0;
    if (rigid) {
        /* equivalent inertance at the node: the force that keeps ar = 0, over the fractional integral */
        double force = -m1 * n1 - c * (car->v1 - car->v2) - k1 * (car->x1 - car->x2);
        if (frac != 0.0)
            car->b = force / frac;
    } else {
        car->b = b_end;
    }
    /* commit the interval to the memory */
    double ar_end = n1 - n2;
    if (car->soe_size) {
        fosusp_soe_push(car->soe_size, car->soe_decay, car->soe_p, car->soe_q, car->soe_u, ar_start, ar_end);
    } else if (car->push) {
        if (car->push(dt, ar_start, ar_end))
            return STEP_HISTORY_FAILED;
    }
    return STEP_OK;
}

/* Advance by car->duration = car->substeps substeps of car->substep with the road input held at
   car->input_x0.  Returns STEP_OK, or STEP_DIVERGED / STEP_HISTORY_FAILED with the state (fast memory
   included) as it was before the call; an exact memory's own arrays are rolled back by its Python owner. */
int fosusp_advance(Car *car)
{
    double x0 = car->input_x0, dt = car->substep, duration = car->duration;
    long long n = car->substeps;
    Car before = *car;
    if (car->soe_size)
        memcpy(car->soe_backup, car->soe_u, (size_t)car->soe_size * sizeof(double));
    if (x0 != car->stair) {
        car->stair_length = car->time - car->stair_start;
        car->stair_before = car->stair;
        car->stair = x0;
        car->stair_start = car->time;
    }
    double since = car->time - car->stair_start;
    int status = STEP_OK;
    for (long long j = 0; j < n && status == STEP_OK; j++)
        status = substep(car, x0, dt, since + (double)j * dt);
    car->time += duration;
    car->dt = dt;
    car->w_node = car->w_end;
    if (status == STEP_OK && !finite_state(car))
        status = STEP_DIVERGED;
    if (status != STEP_OK) {
        double time = car->time, x1 = car->x1, x2 = car->x2;
        *car = before;
        if (car->soe_size)
            memcpy(car->soe_u, car->soe_backup, (size_t)car->soe_size * sizeof(double));
        car->failed_time = time;
        car->failed_x1 = x1;
        car->failed_x2 = x2;
    }
    return status;
}

/* Outputs at the current node with the input car->output_x0 as set, in the order of
   quarter_car.OUTPUT_NAMES: the Real ones into out, the Integer ones (the last three) into counts. */
void fosusp_outputs(const Car *car, double *out, long long *counts)
{
    double x0 = car->output_x0;
    double limit[3];
    if (x0 == car->x0) {
        limit[0] = car->a1;
        limit[1] = car->a2;
        limit[2] = -car->m1 * car->a1 - car->c * (car->v1 - car->v2) - car->k1 * (car->x1 - car->x2);
    } else if (car->mode == MODE_SLIDING) {
        sliding_limit(car, x0, limit);
    } else {
        fosusp_right_limit(car, x0, car->b, car->w_node, limit);
    }
    out[0] = limit[0];
    out[1] = car->x1 - car->x2;
    out[2] = car->kt * (car->x2 - x0);
    out[3] = car->x1;
    out[4] = car->x2;
    out[5] = car->v1;
    out[6] = car->v2;
    out[7] = car->v1 - car->v2;
    out[8] = limit[0] - limit[1];
    out[9] = limit[2];
    out[10] = car->b;
    out[11] = car->command;
    counts[0] = car->mode == MODE_MAX;
    counts[1] = car->mode == MODE_SLIDING;
    counts[2] = car->switch_count;
}
