/* The compiled kernel's records: the quarter car's state and the two fractional memories.
   Internal to the model core (its .c files); the packagings use model.h only. */
#ifndef FOSUSP_KERNEL_H
#define FOSUSP_KERNEL_H

#include "model.h"   /* FOSUSP_API */

enum { MODE_MIN = 0, MODE_MAX = 1, MODE_SLIDING = 2 };
enum { VALVE_PASSIVE = 0, VALVE_IDEAL = 1, VALVE_LAGGED = 2 };
enum { STEP_OK = 0, STEP_DIVERGED = 1 };

/* substep lengths within this relative distance share their coefficients: the memory takes them as equal
   (a master's (k+1) h - k h), an error far below the integrator's own */
#define FOSUSP_SAME_STEP 1e-8

/* most recent intervals the fast memory integrates exactly (see Memory) */
#define RECENT_CAPACITY 64
/* substep lengths whose coefficients a fast memory keeps (a master uses one or two) */
#define COEFFICIENT_SLOTS 8

/* What substeps of one length dt need of the sum of exponentials: decay = exp(-s dt), wdecay = w decay;
   fold_p, fold_q: the weights, in the history vector, of the start and end values of an interval of
   length dt that ended dt ago; prev_start, prev_end: that interval's exact weights one more dt later;
   w_start, w_end: the newest interval's exact weights. */
typedef struct {
    double dt;
    double *decay, *wdecay, *fold_p, *fold_q;
    double prev_start, prev_end, w_start, w_end;
} Coefficients;

/* The fast fractional memory: I^beta g of the committed past, g piecewise linear.
   The past is split at the end of the oldest recent interval.  Before it, the sum of exponentials:
   u_i = integral of g(t') exp(-s_i (t - t')) over that past, t the current node, accurate while every
   distance it is evaluated at is at least tau_min.  After it, the recent intervals, integrated exactly
   against the kernel: an interval joins the exponentials (is folded) once it ended at least tau_min
   before the node, so the exponentials are never asked for a shorter distance, whatever the next step.
   With substeps of at least tau_min only the newest interval is recent; shorter ones stay exact until
   they age.  More than RECENT_CAPACITY of them within tau_min: the two neighbours shortest together are
   joined into one linear piece (merge_shortest). */
typedef struct {
    int size;                     /* number of exponentials */
    double alpha, gamma1;         /* kernel tau^-alpha / Gamma(1 - alpha); gamma1 = Gamma(1 - alpha) */
    double tau_min, tau_max, tolerance;   /* the kernel's range and accuracy (soe.c) */
    double *rates, *weights;      /* s_i, w_i */
    double *u, *backup;           /* the history vector, and the other buffer (see MemoryMark) */
    int marked;                   /* u is the vector memory_mark kept: the next change writes into backup and
                                     swaps the two, so the kept one stays as it was */
    const Coefficients *use;      /* those of the substep length in use (memory_use) */
    const Coefficients *summed;   /* the coefficients `sum` was taken with (NULL: no sum of the present u) */
    double sum;                   /* sum_i wdecay_i u_i of the present u: the push of a regular step takes it
                                     in its own loop, so the next substep's history need not read u again */
    Coefficients slot[COEFFICIENT_SLOTS];
    int slots, next_slot;
    /* recent intervals, oldest first: length, values of g at start and end, time from its end to the node */
    int recent;
    double length[RECENT_CAPACITY], start[RECENT_CAPACITY], end[RECENT_CAPACITY], age[RECENT_CAPACITY];
} Memory;

/* What a step may change in a fast memory, kept to undo a diverged step: the recent intervals (only the
   first `recent` entries are copied, usually one).  The history vector is not copied: the first change after
   the mark writes into the memory's other buffer (Memory.marked), where the marked one then waits.  Copying
   the whole Memory record instead (2.7 kB) was a third of the cost of a communication step. */
typedef struct {
    int recent;
    double length[RECENT_CAPACITY], start[RECENT_CAPACITY], end[RECENT_CAPACITY], age[RECENT_CAPACITY];
} MemoryMark;

/* The exact memory: every interval (length, mean and slope of g), integrated against the exact kernel at
   every substep; cost and storage grow with the step count.  The reference the fast memory is tested by. */
typedef struct {
    double alpha, gamma1;
    long long steps, capacity;
    double *lengths, *sigma, *kappa;
} ExactMemory;

typedef struct {
    /* parameters */
    double m1, m2, c, k1, kt, b_max, b_min;
    int valve;               /* VALVE_* */
    /* coefficients of the current substep length */
    double w_start, w_end;   /* exact weights of the newest interval's start and end values */
    double w_output;         /* w_end of a substep of internal_step: the weight the outputs give a new input */
    double valve_decay;      /* exp(-dt / valve_time_constant) (lagged valve) */
    double coefficient_dt;   /* the substep length the coefficients in use were computed for (the memory's
                                interval length; equal to the substep within FOSUSP_SAME_STEP) */
    Memory *memory;          /* fast memory (NULL: exact memory or none) */
    ExactMemory *exact;      /* exact memory (NULL: fast memory or none), room reserved for the step */
    /* state */
    double time, x1, x2, v1, v2, a1, a2, frac, x0;
    double x0_previous;      /* the road input at the start of the last communication step (sensed road) */
    double previous_duration;   /* that step's length (0 before the first step) */
    int mode;
    double b, command;
    long long switch_count, transitions;
    /* where a diverged step went (for the error message) */
    double failed_time, failed_x1, failed_x2;
    /* the step's arguments */
    double input_x0;         /* road input at the step's start */
    double input_slope;      /* its rate over the step [m/s], where the master gave it */
    int slope_given;         /* 1: the road is input_x0 + input_slope (t - t_step); 0: held (and sensed) */
    long long substeps;      /* number of substeps */
    double substep;          /* their length */
    double duration;         /* the communication step (substeps * substep up to rounding) */
} Car;

/* kernel.c */
FOSUSP_API void fosusp_interval_moments(double alpha, double gamma1, double near, double length, double *out);
void interval_weights(double alpha, double gamma1, double near, double length, double *w_start, double *w_end);
void soe_coefficients(const Memory *m, double dt, Coefficients *c);
double memory_history(const Memory *m, double dt);
void memory_push(Memory *m, double dt, double start, double end);
void memory_mark(Memory *m, MemoryMark *mark);
void memory_rewind(Memory *m, const MemoryMark *mark);
double exact_history(const ExactMemory *e, double dt);
void exact_push(ExactMemory *e, double dt, double start, double end);
void fosusp_right_limit(const Car *car, double x0, double b, double weight, double *out);
int car_advance(Car *car);
void car_outputs(const Car *car, double x0, double *out, int *counts);

/* soe.c: the sum-of-exponentials kernel for order alpha, accurate to tolerance on [tau_min, tau_max]:
   returns the number of exponentials it needs, and writes them into rates and weights only if that number
   fits in capacity (a call with capacity 0 asks for the number). */
int soe_build(double alpha, double tau_min, double tau_max, double tolerance, double *rates, double *weights,
              int capacity);

#endif
