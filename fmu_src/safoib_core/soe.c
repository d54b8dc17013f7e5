/* The sum-of-exponentials kernel of the fast fractional memory: K(tau) = tau^-alpha / Gamma(1 - alpha)
   ~ sum_i w_i exp(-s_i tau), accurate to a relative tolerance for tau in [tau_min, tau_max].

   Built from the trapezoidal rule in x = log s applied to the Laplace representation
   K(tau) = sin(pi alpha)/pi * int exp(alpha x) exp(-e^x tau) dx, with every node below the truncation
   lumped into one moment-matched exponential.  The tolerance is split in three:
   - the step h in x: the trapezoidal rule's error (Poisson summation) is 2 |Gamma(alpha + 2 pi i / h)| /
     Gamma(alpha) relative; h is the largest step that keeps it within the share;
   - the top: rates s above S leave out Gamma(alpha, S tau) / Gamma(alpha) <= (S tau)^(alpha-1) e^(-S tau) /
     Gamma(alpha) relative (the integrand's power is at most its value at the cut, as alpha <= 1);
     S is where that bound meets the share at tau = tau_min;
   - the bottom: the lumped node is exact to first order; its second moment sets the cut.
   Construction takes microseconds, so every fractional order can have its own kernel. */

#include <math.h>

#include "kernel.h"

#define PI 3.14159265358979323846

/* log |Gamma(x + i y)| for x > 0: the recurrence up to x >= 10, then Stirling's series (error below 1e-13). */
static double log_abs_gamma(double x, double y)
{
    double shift = 0.0;
    while (x < 10.0) {
        shift += 0.5 * log(x * x + y * y);
        x += 1.0;
    }
    double r2 = x * x + y * y;
    double a = x / r2, b = -y / r2;                     /* 1/z */
    double a2 = a * a - b * b, b2 = 2.0 * a * b;         /* 1/z^2 */
    double a3 = a2 * a - b2 * b, b3 = a2 * b + b2 * a;   /* 1/z^3 */
    double a5 = a3 * a2 - b3 * b2, b5 = a3 * b2 + b3 * a2;
    double a7 = a5 * a2 - b5 * b2;
    double series = a / 12.0 - a3 / 360.0 + a5 / 1260.0 - a7 / 1680.0;
    return (x - 0.5) * 0.5 * log(r2) - y * atan2(y, x) - x + 0.5 * log(2.0 * PI) + series - shift;
}

/* ln Gamma(x) for 0 < x <= 1, where Gamma is positive and at most 1/x: log of tgamma, which (unlike lgamma)
   writes no global state (lgamma sets signgam: a data race between two instances built on two threads) */
static double log_gamma(double x)
{
    return log(tgamma(x));
}

/* The largest rate S with (S tau_min)^(alpha-1) exp(-S tau_min) / Gamma(alpha) <= eps, at least 1/tau_min. */
static double top_rate(double alpha, double eps, double tau_min)
{
    /* f(X) = -X + (alpha - 1) log X - lgamma(alpha) - log eps decreases from +inf to -inf: bisect in log X */
    double lo = -40.0, hi = 10.0, target = log_gamma(alpha) + log(eps);
    for (int k = 0; k < 200; k++) {
        double mid = 0.5 * (lo + hi), X = exp(mid);
        if (-X + (alpha - 1.0) * mid > target)
            lo = mid;
        else
            hi = mid;
    }
    double X = exp(hi);
    return (X > 1.0 ? X : 1.0) / tau_min;
}

int soe_build(double alpha, double tau_min, double tau_max, double tolerance, double *rates, double *weights,
              int capacity)
{
    double eps = tolerance / 3.0, lg_alpha = log_gamma(alpha);
    double lo = 1e-3, hi = 5.0;
    for (int k = 0; k < 60; k++) {
        double h = 0.5 * (lo + hi);
        if (log(2.0) + log_abs_gamma(alpha, 2.0 * PI / h) - lg_alpha > log(eps))
            hi = h;
        else
            lo = h;
    }
    double h = lo;
    double x_hi = log(top_rate(alpha, eps, tau_min));
    double y = pow(2.0 * eps * (alpha + 2.0) * tgamma(alpha), 1.0 / (alpha + 2.0));
    double x_lo = log(y / tau_max);
    int n = (int)ceil((x_hi - x_lo) / h) + 1;
    if (n + 1 > capacity)
        return n + 1;
    /* sin(pi alpha) = sin(pi (1 - alpha)): near alpha = 1 (mu = 2) the product with the rounded pi would keep
       only the digits of its rounding error; 1 - alpha is exact for alpha >= 1/2 */
    double scale = (alpha > 0.5 ? sin(PI * (1.0 - alpha)) : sin(PI * alpha)) / PI;
    for (int k = 0; k < n; k++) {
        double x = x_lo + h * k;
        rates[k + 1] = exp(x);
        weights[k + 1] = scale * h * exp(alpha * x);
    }
    /* lumped tail: the nodes x_lo - j h, j >= 1 (geometric sums of their weight and first moment) */
    double q0 = exp(-alpha * h), q1 = exp(-(alpha + 1.0) * h);
    double w_tail = scale * h * exp(alpha * x_lo) * q0 / -expm1(-alpha * h);   /* 1 - q0 without cancellation */
    double m_tail = scale * h * exp((alpha + 1.0) * x_lo) * q1 / (1.0 - q1);
    rates[0] = m_tail / w_tail;
    weights[0] = w_tail;
    return n + 1;
}
