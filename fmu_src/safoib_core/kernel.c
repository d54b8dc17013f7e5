/* Time stepping of the SA-FOIB quarter car and its fractional memories: the compiled kernel of the model
   core (model.c owns the records and plans, parameters.c validates, state.c serialises; this file steps).

   The physics, the scheme and the valve are documented in quarter_car.py and fractional_memory.py;
   this file is their one implementation.

   Equations (masses from static equilibrium):
       m1 a1 + c vr + k1 xr + F = 0
       m2 a2 - c vr - k1 xr - F + kt (x2 - x0) = 0,      xr = x1 - x2, vr = xr', ar = a1 - a2
       F = b I^(2-mu) ar                                 (mu = 2: F = b ar)
   Trapezoidal rule (Newmark average acceleration); at a new node I^(2-mu) ar = w_end ar_new + known,
   where known holds the newest interval's start value (weight w_start) and the history.

   Built with IEEE arithmetic (no fast-math): results do not depend on the compiler's freedom. */

#include <math.h>
#include <string.h>

#include "kernel.h"

/* Exact moments of the kernel K(tau) = tau^-alpha / Gamma(1 - alpha) over the distances
   [near, near + length] (near >= 0): out[0] = I0 = int K, out[1] = I1 = int (tau_mid - tau) K.
   An interval on which g has mean sigma and slope kappa (in time) contributes I0 sigma + I1 kappa.
   I0 is written with expm1/log1p, and I1 far from the singularity as a series in length / tau_mid,
   because the closed forms cancel there. */
FOSUSP_API void fosusp_interval_moments(double alpha, double gamma1, double near, double length, double *out)
{
    double far = near + length, mid = near + 0.5 * length, a1 = 1.0 - alpha;
    double i0;
    if (near > 0.0)
        i0 = pow(near, a1) * expm1(a1 * log1p(length / near)) / (a1 * gamma1);
    else
        i0 = pow(far, a1) / (a1 * gamma1);
    double r = 0.5 * length / mid, i1;
    if (r < 1.0 / 16.0) {
        /* I1 = mid^-alpha / Gamma(1-alpha) sum_{k odd} (alpha)_k / k! 2 r^k / (k + 2) (length/2)^2 */
        double coefficient = alpha, rk = r, series = 0.0;
        for (int k = 1; k < 12; k += 2) {
            if (k > 1)
                coefficient *= (alpha + k - 2) * (alpha + k - 1) / ((double)(k - 1) * k);
            series += coefficient * 2.0 * rk / (k + 2);
            rk *= r * r;
        }
        i1 = series * pow(mid, -alpha) * (0.25 * length * length) / gamma1;
    } else if (near == 0.0) {
        /* far^(2-alpha) (1/(2 a1) - 1/(2 - alpha)) written without its cancellation as alpha -> 0 */
        i1 = pow(far, 2.0 - alpha) * alpha / (2.0 * a1 * (2.0 - alpha) * gamma1);
    } else {
        /* far^a1 - near^a1 as a product with expm1: a1 -> 0 (mu -> 2) would cancel every digit */
        double rise = near > 0.0 ? pow(near, a1) * expm1(a1 * log1p(length / near)) : pow(far, a1);
        i1 = (mid * rise / a1 - (pow(far, 2.0 - alpha) - pow(near, 2.0 - alpha)) / (2.0 - alpha)) / gamma1;
    }
    out[0] = i0;
    out[1] = i1;
}

/* Exact weights (of the start and end values of g) of an interval of length `length` whose end lies
   `near` before the time the integral is evaluated at. */
void interval_weights(double alpha, double gamma1, double near, double length, double *w_start, double *w_end)
{
    double moments[2];
    fosusp_interval_moments(alpha, gamma1, near, length, moments);
    *w_start = 0.5 * moments[0] - moments[1] / length;
    *w_end = 0.5 * moments[0] + moments[1] / length;
}

/* Exact memory: I^beta g of every committed interval, dt after the newest.  Distances are summed from
   the lengths, newest first (differences of absolute times would lose the digits of a short step). */
double exact_history(const ExactMemory *e, double dt)
{
    double moments[2], history = 0.0, near = dt;
    for (long long j = e->steps - 1; j >= 0; j--) {
        fosusp_interval_moments(e->alpha, e->gamma1, near, e->lengths[j], moments);
        history += moments[0] * e->sigma[j] + moments[1] * e->kappa[j];
        near += e->lengths[j];
    }
    return history;
}

/* Exact memory: commit an interval (the owner reserved the room before the step). */
void exact_push(ExactMemory *e, double dt, double start, double end)
{
    long long j = e->steps++;
    e->lengths[j] = dt;
    e->sigma[j] = 0.5 * (start + end);
    e->kappa[j] = (end - start) / dt;
}

/* Weights (p, q) of an interval of length dt, on which g goes linearly from start to end, in a history
   value u of rate s referred to the interval's end: p start + q end = int g(t') exp(-s (t_end - t')). */
static void soe_interval(double s, double dt, double *p, double *q)
{
    double z = s * dt;
    double a = z > 0.0 ? -expm1(-z) / z : 1.0;         /* int_0^1 e^(-z v) dv */
    double g;                                           /* int_0^1 (1/2 - v) e^(-z v) dv */
    if (z < 0.1) {
        double term = 1.0;
        g = 0.0;
        for (int k = 1; k < 12; k++) {
            term *= z / k;
            g += (k % 2 ? 1.0 : -1.0) * term * k / (2.0 * (k + 1) * (k + 2));
        }
    } else {
        g = 0.5 * (-expm1(-z)) / z - (1.0 - exp(-z) * (1.0 + z)) / (z * z);
    }
    *p = dt * (0.5 * a - g);
    *q = dt * (0.5 * a + g);
}

/* The fast memory's coefficients of the substep length dt (see Coefficients); c's arrays have m->size room. */
void soe_coefficients(const Memory *m, double dt, Coefficients *c)
{
    for (int i = 0; i < m->size; i++) {
        double p, q, d = exp(-m->rates[i] * dt);
        soe_interval(m->rates[i], dt, &p, &q);
        c->decay[i] = d;
        c->wdecay[i] = m->weights[i] * d;
        c->fold_p[i] = d * p;
        c->fold_q[i] = d * q;
    }
    interval_weights(m->alpha, m->gamma1, dt, dt, &c->prev_start, &c->prev_end);
    interval_weights(m->alpha, m->gamma1, 0.0, dt, &c->w_start, &c->w_end);
    c->dt = dt;
}

/* sum_i wdecay_i u_i in four partial sums: one running sum is a chain of dependent additions (about 80 of
   them), which was the longest part of a substep; four chains run side by side (a step costs 0.32 us instead
   of 0.42).  regular_push takes the same sums in the same order, so a sum it took is this one to the bit. */
static double history_sum(const double *wdecay, const double *u, int size)
{
    double part[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 0;
    for (; i + 4 <= size; i += 4) {
        part[0] += wdecay[i] * u[i];
        part[1] += wdecay[i + 1] * u[i + 1];
        part[2] += wdecay[i + 2] * u[i + 2];
        part[3] += wdecay[i + 3] * u[i + 3];
    }
    for (; i < size; i++)
        part[0] += wdecay[i] * u[i];
    return (part[0] + part[1]) + (part[2] + part[3]);
}

/* Fast memory: I^beta of the committed past at dt after the node (m->use holds the coefficients of dt). */
double memory_history(const Memory *m, double dt)
{
    const Coefficients *c = m->use;
    double history = m->summed == c ? m->sum : history_sum(c->wdecay, m->u, m->size);
    if (m->recent == 1 && m->length[0] == dt) {        /* regular steps: the newest interval alone */
        history += c->prev_start * m->start[0] + c->prev_end * m->end[0];
    } else {
        for (int j = 0; j < m->recent; j++) {
            double ws, we;
            interval_weights(m->alpha, m->gamma1, m->age[j] + dt, m->length[j], &ws, &we);
            history += ws * m->start[j] + we * m->end[j];
        }
    }
    return history;
}

/* Keep what a step may change (MemoryMark; the history vector by Memory.marked) and put it back. */
void memory_mark(Memory *m, MemoryMark *mark)
{
    size_t bytes = (size_t)m->recent * sizeof(double);
    mark->recent = m->recent;
    memcpy(mark->length, m->length, bytes);
    memcpy(mark->start, m->start, bytes);
    memcpy(mark->end, m->end, bytes);
    memcpy(mark->age, m->age, bytes);
    m->marked = 1;
}

void memory_rewind(Memory *m, const MemoryMark *mark)
{
    size_t bytes = (size_t)mark->recent * sizeof(double);
    m->recent = mark->recent;
    memcpy(m->length, mark->length, bytes);
    memcpy(m->start, mark->start, bytes);
    memcpy(m->end, mark->end, bytes);
    memcpy(m->age, mark->age, bytes);
    if (!m->marked) {   /* changed since the mark: the marked vector is in the other buffer */
        double *kept = m->backup;
        m->backup = m->u;
        m->u = kept;
        m->marked = 1;
    }
    m->summed = NULL;
}

/* The buffer a change of the history vector writes into: u itself, or, first after memory_mark, the other
   buffer, which becomes u (the marked vector, read as *old, stays untouched in backup). */
static double *changed_vector(Memory *m, const double **old)
{
    *old = m->u;
    m->summed = NULL;
    if (m->marked) {
        double *fresh = m->backup;
        m->backup = m->u;
        m->u = fresh;
        m->marked = 0;
    }
    return m->u;
}

/* Remove recent interval j (the later ones move up). */
static void drop_recent(Memory *m, int j)
{
    size_t later = (size_t)(m->recent - j - 1) * sizeof(double);
    memmove(m->length + j, m->length + j + 1, later);
    memmove(m->start + j, m->start + j + 1, later);
    memmove(m->end + j, m->end + j + 1, later);
    memmove(m->age + j, m->age + j + 1, later);
    m->recent -= 1;
}

/* Move the oldest recent interval into the exponentials (u already refers to the node). */
static void fold_oldest(Memory *m)
{
    double length = m->length[0], start = m->start[0], end = m->end[0], age = m->age[0];
    for (int i = 0; i < m->size; i++) {
        double p, q;
        soe_interval(m->rates[i], length, &p, &q);
        m->u[i] += exp(-m->rates[i] * age) * (p * start + q * end);
    }
    drop_recent(m, 0);
}

/* All recent intervals are younger than tau_min: join the two neighbours that are shortest together
   into the one linear piece with the same integral and first moment (the least-squares line through
   both), which keeps the kernel exact and approximates g only over the shortest stretch of time. */
static void merge_shortest(Memory *m)
{
    int j = 0;
    for (int k = 1; k + 1 < m->recent; k++)
        if (m->length[k] + m->length[k + 1] < m->length[j] + m->length[j + 1])
            j = k;
    double l1 = m->length[j], l2 = m->length[j + 1], length = l1 + l2;
    double mean1 = 0.5 * (m->start[j] + m->end[j]), mean2 = 0.5 * (m->start[j + 1] + m->end[j + 1]);
    double rise1 = m->end[j] - m->start[j], rise2 = m->end[j + 1] - m->start[j + 1];
    double mean = (l1 * mean1 + l2 * mean2) / length;
    /* first moment about the joint midpoint: the pieces' means at their own midpoints plus their slopes */
    double moment = l1 * mean1 * (-0.5 * l2) + l2 * mean2 * (0.5 * l1) + (rise1 * l1 * l1 + rise2 * l2 * l2) / 12.0;
    double rise = 12.0 * moment / (length * length);
    m->length[j] = length;
    m->start[j] = mean - 0.5 * rise;
    m->end[j] = mean + 0.5 * rise;
    m->age[j] = m->age[j + 1];
    drop_recent(m, j + 1);
}

/* A regular step's push: the interval before ages by dt and is folded into u (from the values of *old), and
   the next history's sum is taken in the same loop, by history_sum's partial sums in its order. */
static void regular_push(Memory *m, const Coefficients *c)
{
    const double *old;
    double *u = changed_vector(m, &old);
    double s = m->start[0], e = m->end[0];
    double part[4] = {0.0, 0.0, 0.0, 0.0};
    int i = 0;
    const double *decay = c->decay, *fold_p = c->fold_p, *fold_q = c->fold_q, *wdecay = c->wdecay;
    for (; i + 4 <= m->size; i += 4) {
        double v0 = decay[i] * old[i] + fold_p[i] * s + fold_q[i] * e;
        double v1 = decay[i + 1] * old[i + 1] + fold_p[i + 1] * s + fold_q[i + 1] * e;
        double v2 = decay[i + 2] * old[i + 2] + fold_p[i + 2] * s + fold_q[i + 2] * e;
        double v3 = decay[i + 3] * old[i + 3] + fold_p[i + 3] * s + fold_q[i + 3] * e;
        u[i] = v0;
        u[i + 1] = v1;
        u[i + 2] = v2;
        u[i + 3] = v3;
        part[0] += wdecay[i] * v0;
        part[1] += wdecay[i + 1] * v1;
        part[2] += wdecay[i + 2] * v2;
        part[3] += wdecay[i + 3] * v3;
    }
    for (; i < m->size; i++) {
        double v = decay[i] * old[i] + fold_p[i] * s + fold_q[i] * e;
        u[i] = v;
        part[0] += wdecay[i] * v;
    }
    m->sum = (part[0] + part[1]) + (part[2] + part[3]);
    m->summed = c;
}

/* Fast memory: commit a substep of length dt on which g went linearly from start to end. */
void memory_push(Memory *m, double dt, double start, double end)
{
    const Coefficients *c = m->use;
    if (m->recent == 1 && m->length[0] == dt && dt >= m->tau_min) {
        /* regular steps: the interval before ages by dt and is folded; the new one is the newest */
        regular_push(m, c);
        m->start[0] = start;
        m->end[0] = end;
        return;
    }
    const double *old;
    double *u = changed_vector(m, &old);
    for (int i = 0; i < m->size; i++)
        u[i] = old[i] * c->decay[i];
    for (int j = 0; j < m->recent; j++)
        m->age[j] += dt;
    if (m->recent == RECENT_CAPACITY)
        merge_shortest(m);
    int k = m->recent++;
    m->length[k] = dt;
    m->start[k] = start;
    m->end[k] = end;
    m->age[k] = 0.0;
    while (m->recent > 1 && m->age[0] >= m->tau_min)
        fold_oldest(m);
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

/* The road the valve senses, `since` seconds after the start of the communication step.  Where the master
   gave the road's slope, the road itself: input_x0 + input_slope since.  A held input is a staircase; the
   valve senses its piecewise-linear reconstruction through the middle of the last change, with the slope
   of that change over the last step, for as long as that step lasted, then back to the held value over as
   long again (a held constant stays a constant).  Linear in the input values and continuous in the step
   lengths: an input changed by d changes the sensed road by at most d, however the master cuts its steps. */
static double sensed_road(const Car *car, double since)
{
    double held = car->input_x0, length = car->previous_duration;
    if (car->slope_given)
        return held + car->input_slope * since;
    if (!(length > 0.0))
        return held;
    double jump = held - car->x0_previous;
    double ratio = since / length;
    if (ratio <= 1.0)
        return held + jump * (ratio - 0.5);
    double rest = 2.0 - ratio;
    return held + 0.5 * jump * (rest > 0.0 ? rest : 0.0);
}

/* x y >= 0, without forming the product (which underflows for tiny amplitudes) */
static int same_sign(double x, double y)
{
    return !((x < 0.0 && y > 0.0) || (x > 0.0 && y < 0.0));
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

static double admissible(const Car *car, double b)
{
    return fmin(fmax(b, car->b_min), car->b_max);   /* fmax/fmin also turn a NaN into a bound */
}

/* The node equation at a substep start on the road x0s, solved for the sign of the relative acceleration: with
   inertance b just after the start, ar(b) has the sign of numerator - b base (its denominator is positive). */
static void valve_balance(const Car *car, double x0s, double *numerator, double *base)
{
    double tyre = car->kt * car->m1 / (car->m1 + car->m2);
    *numerator = tyre * (car->x2 - x0s) - car->c * (car->v1 - car->v2) - car->k1 * (car->x1 - car->x2);
    *base = car->frac - car->w_end * (car->a1 - car->a2);
}

/* Decide the valve at a substep start on the sensed road x0s: the inertance at the start (*b) and at the end
   of the substep (*b_end; in the sliding regime sliding_end gives the end). */
static void select_valve(Car *car, double x0s, double *b, double *b_end)
{
    double vr = car->v1 - car->v2, numerator, base;
    valve_balance(car, x0s, &numerator, &base);
    if (car->valve == VALVE_IDEAL) {
        /* Filippov reading: each candidate is consistent if the sign of ar(b) agrees with the law */
        int max_ok = same_sign(numerator - car->b_max * base, vr);
        int min_ok = !same_sign(numerator - car->b_min * base, vr);
        int mode;
        if (max_ok && min_ok)
            mode = car->mode != MODE_SLIDING ? car->mode : MODE_MAX;
        else if (max_ok || min_ok)
            mode = max_ok ? MODE_MAX : MODE_MIN;
        else
            mode = MODE_SLIDING;
        change_mode(car, mode);
        if (mode == MODE_SLIDING)   /* the equivalent inertance that keeps ar = 0: in [b_min, b_max) but for rounding */
            car->command = admissible(car, numerator / base);
        else
            car->command = mode == MODE_MAX ? car->b_max : car->b_min;
        *b = *b_end = car->command;
        return;
    }
    /* lagged valve: the command from the sign of ar with the inertance as it is; b relaxes towards it over
       the substep.  The command reverses where b passes the equivalent inertance numerator / base (ar = 0):
       a relaxation that would pass it stops there, and the valve slides with b at the equivalent inertance
       (a continuous inertance; as the time constant goes to 0 this is the ideal valve's sliding regime). */
    double target = same_sign(numerator - car->b * base, vr) ? car->b_max : car->b_min;
    double relaxed = target + (car->b - target) * car->valve_decay;
    double equivalent = base != 0.0 ? numerator / base : NAN;
    *b = car->b;
    if (equivalent >= fmin(car->b, relaxed) && equivalent <= fmax(car->b, relaxed)) {
        change_mode(car, MODE_SLIDING);
        car->command = *b_end = equivalent;
        return;
    }
    change_mode(car, target == car->b_max ? MODE_MAX : MODE_MIN);
    car->command = target;
    *b_end = relaxed;
}

/* Sliding regime: the equivalent inertance at the end of a substep of length dt that keeps the relative
   motion rigid on the sensed road x0s there, from the predictors xs, vs of the trapezoidal rule and the
   history part `known` of the fractional integral (which is all of it while ar = 0).  The valve can
   provide only [b_min, b_max]: where the rigid motion would need more or less, the valve stays at that
   bound, the motion leaves the sliding surface and the next substep's decision takes the mode it is
   consistent with. */
static double sliding_end(const Car *car, double x0s, double dt, double xs1, double xs2, double vs1,
                          double vs2, double known)
{
    double quarter = 0.25 * dt * dt, half = 0.5 * dt;
    double a = -car->kt * (xs2 - x0s) / (car->m1 + car->m2 + quarter * car->kt);   /* common acceleration */
    double vr = (vs1 + half * a) - (vs2 + half * a), xr = (xs1 + quarter * a) - (xs2 + quarter * a);
    double force = -car->m1 * a - car->c * vr - car->k1 * xr;
    return admissible(car, known != 0.0 ? force / known : car->command);
}

static int finite_state(const Car *car)
{
    return isfinite(car->x1 + car->x2 + car->v1 + car->v2 + car->a1 + car->a2 + car->frac);
}

/* The road at the start of substep j of the step (the same expression wherever a node's road is needed). */
static double road_at(const Car *car, long long j)
{
    return car->slope_given ? car->input_x0 + car->input_slope * ((double)j * car->substep) : car->input_x0;
}

/* Substep j of the communication step: the road goes linearly from road_at(j) to road_at(j + 1). */
static void substep(Car *car, long long j)
{
    double dt = car->substep, since = (double)j * dt, x0 = road_at(car, j), x0_end = road_at(car, j + 1);
    double b = car->b, b_end = car->b;
    double start[3];
    if (car->valve != VALVE_PASSIVE)
        select_valve(car, sensed_road(car, since), &b, &b_end);
    if (x0 != car->x0 || b != car->b)
        fosusp_right_limit(car, x0, b, car->w_end, start);
    else {
        start[0] = car->a1;
        start[1] = car->a2;
    }
    double a1 = start[0], a2 = start[1];
    double ar_start = a1 - a2;
    double known = car->w_start * ar_start;
    if (car->memory)
        known += memory_history(car->memory, car->coefficient_dt);
    else if (car->exact)
        known += exact_history(car->exact, dt);
    double m1 = car->m1, m2 = car->m2, c = car->c, k1 = car->k1, kt = car->kt;
    double half = 0.5 * dt, quarter = 0.25 * dt * dt;
    /* predictors: x_new = xs + quarter a_new, v_new = vs + half a_new */
    double v1 = car->v1, v2 = car->v2;
    double vs1 = v1 + half * a1, vs2 = v2 + half * a2;
    double xs1 = car->x1 + dt * v1 + quarter * a1;
    double xs2 = car->x2 + dt * v2 + quarter * a2;
    if (car->mode == MODE_SLIDING) {
        /* the valve goes linearly from the equivalent inertance at the start to the one at the end; a lagged
           valve only as far as its time constant lets it move in dt */
        b_end = sliding_end(car, sensed_road(car, since + dt), dt, xs1, xs2, vs1, vs2, known);
        if (car->valve == VALVE_LAGGED) {
            double low = car->b_min + (b - car->b_min) * car->valve_decay;
            double high = car->b_max + (b - car->b_max) * car->valve_decay;
            b_end = fmin(fmax(b_end, low), high);
        }
        car->command = b_end;
    }
    double fs = c * (vs1 - vs2) + k1 * (xs1 - xs2) + b_end * known;
    double r2 = fs - kt * (xs2 - x0_end);
    double sigma = half * c + quarter * k1 + b_end * car->w_end;
    double s11 = m1 + sigma, s22 = m2 + sigma + quarter * kt;
    double det = s11 * s22 - sigma * sigma;
    double n1 = (sigma * r2 - s22 * fs) / det;
    double n2 = (s11 * r2 - sigma * fs) / det;
    car->x1 = xs1 + quarter * n1;
    car->x2 = xs2 + quarter * n2;
    car->v1 = vs1 + half * n1;
    car->v2 = vs2 + half * n2;
    car->a1 = n1;
    car->a2 = n2;
    car->frac = car->w_end * (n1 - n2) + known;
    car->x0 = x0_end;
    car->b = b_end;
    /* commit the interval to the memory */
    double ar_end = n1 - n2;
    if (car->memory)
        memory_push(car->memory, car->coefficient_dt, ar_start, ar_end);
    else if (car->exact)
        exact_push(car->exact, dt, ar_start, ar_end);
}

/* Advance by car->duration = car->substeps substeps of car->substep from the road input car->input_x0 (with
   car->input_slope where car->slope_given), the substep length's coefficients in use, an exact memory with
   room for the substeps.  Returns STEP_OK, or STEP_DIVERGED with the state (memories included) as it was
   before the call. */
int car_advance(Car *car)
{
    long long n = car->substeps;
    Car before = *car;
    MemoryMark mark;
    long long exact_before = car->exact ? car->exact->steps : 0;
    if (car->memory)
        memory_mark(car->memory, &mark);
    for (long long j = 0; j < n; j++)
        substep(car, j);
    car->x0_previous = car->input_x0;
    car->previous_duration = car->duration;
    car->time += car->duration;
    int status = finite_state(car) ? STEP_OK : STEP_DIVERGED;
    if (status != STEP_OK) {
        double time = car->time, x1 = car->x1, x2 = car->x2;
        *car = before;
        if (car->memory)
            memory_rewind(car->memory, &mark);
        if (car->exact)
            car->exact->steps = exact_before;
        car->failed_time = time;
        car->failed_x1 = x1;
        car->failed_x2 = x2;
    }
    return status;
}

/* Outputs at the current node with the input x0 as set, in the order of the output table (parameters.c):
   the Real ones into out, the Integer ones into counts. */
void car_outputs(const Car *car, double x0, double *out, int *counts)
{
    double limit[3];
    if (x0 == car->x0) {
        limit[0] = car->a1;
        limit[1] = car->a2;
        limit[2] = car->b * car->frac;
    } else {
        /* the jump a new input causes, with the weight of a substep of internal_step (the coming substep's
           length is not known yet): a function of the state and the input only */
        fosusp_right_limit(car, x0, car->b, car->w_output, limit);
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
    counts[2] = car->switch_count > 2147483647LL ? 2147483647 : (int)car->switch_count;
}
