/* The compiled rest-to-rest parametrisation of olp.motion.topp (issue 15): one call does what
 * topp.parametrise does through toppra's seidel solver wrapper, with the same numbers:
 *
 *  - the path's first and second derivatives at the grid points, from the scipy PPoly's
 *    coefficients (its interval search and its evaluation of one local polynomial: the same sums
 *    in the same order);
 *  - the constraint rows of topp's two constraint objects as the wrapper lays them out: per grid
 *    point two rows for the next controllable set, then a u + b x - 1 <= 0 and -a u - b x - 1 <= 0
 *    for the normalised acceleration rows at the point and at the next one (interpolation), the
 *    speed bound as the bound on x (the wrapper's product with F = [I; -I] only copies and negates:
 *    written here as a sum that starts from +0, which is what the product gives, signs of zero too);
 *  - the wrapper's stage-wise solves: Seidel's two-variable LP (each violated row in turn, the
 *    others projected onto it and a one-variable LP solved on the line), the one-variable LP where
 *    x is fixed, the warm start of the "upper" and "lower" solvers (the two active rows of the last
 *    solve tried first), toppra's tolerances (1e-10 in the LPs, 1e-8 for parallel rows, 1e8 bounds);
 *  - topp.rest_to_rest's passes: the controllable sets backwards from rest (the lower end 0 where
 *    the next set reaches rest), the controllability test at the start (toppra's SMALL), the
 *    forward pass with toppra's remedy for a stage made infeasible by rounding (MAX_TRIES times
 *    x - TINY or 0.999 x) and its margin on the next x (x - TINY or 0.9999 x).
 *
 * Our own code for the operations of toppra's seidel solver (its Cython source, toppra 0.6's
 * cy_seidel_solverwrapper.pyx, read for the order of the operations and the tolerances), and of
 * scipy's PPoly evaluation; the Python path (toppra itself, pinned 0.6.10) stays the reference and
 * tests/motion/test_topp_kernel.py holds the two equal to the bit.
 * Build with -ffp-contract=off: a fused multiply-add would change the last bits.
 *
 * No numpy C API: arrays come in through the buffer protocol (C-contiguous float64); an array the
 * kernel does not take makes the call return NOT_TAKEN and the caller runs toppra.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* what rest_to_rest returns */
enum { DONE = 0, NOT_CONTROLLABLE = 1, GAVE_UP = 2, BAD_GRID = 3, NOT_TAKEN = 4 };

/* toppra's seidel wrapper */
static const double LP_TINY = 1e-10;  /* a coefficient smaller is zero; a row holds within it */
static const double LP_SMALL = 1e-8;  /* a parallel row infeasible by more than this */
static const double VAR_BOUND = 1e8;  /* |u| and x at most this */
static const double LINE_BOUND = 1e10; /* the bounds of the one-variable LP on a line */
/* toppra.constants, for the passes */
static const double PASS_TINY = 1e-8;
static const double PASS_SMALL = 1e-5;
static const int MAX_TRIES = 10;

/* -- the PPoly ------------------------------------------------------------------------------- */

/* scipy's interval of xval among rising breakpoints x[0..nx-1]: x[i] <= xval < x[i+1], the last
 * one closed on the right, the end intervals beyond the ends (extrapolate), -1 for NaN or outside
 * without extrapolation */
static Py_ssize_t find_interval(const double *x, Py_ssize_t nx, double xval, int extrapolate)
{
    const double a = x[0], b = x[nx - 1];
    if (!(a <= xval && xval <= b)) {
        if (xval < a && extrapolate)
            return 0;
        if (xval > b && extrapolate)
            return nx - 2;
        return -1;
    }
    if (xval == b)
        return nx - 2;
    Py_ssize_t lo = 0, hi = nx - 2; /* x[lo] <= xval < x[hi + 1] */
    while (lo < hi) {
        const Py_ssize_t mid = (lo + hi + 1) / 2;
        if (xval < x[mid])
            hi = mid - 1;
        else
            lo = mid;
    }
    return lo;
}

/* the dx-th derivative (dx >= 1) of the local polynomial c[:, ci, cj] (highest power first, k
 * coefficients) at s from its interval's start: scipy's sum, the lowest power first, each term
 * coefficient * s^p * (falling factorial) */
static double poly_derivative(const double *c, Py_ssize_t k, Py_ssize_t stride, double s, int dx)
{
    double res = 0.0, z = 1.0;
    for (Py_ssize_t p = dx; p < k; p++) {
        double factor = 1.0;
        for (Py_ssize_t f = p; f > p - dx; f--)
            factor *= (double)f;
        res = res + c[(k - p - 1) * stride] * z * factor;
        if (p < k - 1)
            z *= s;
    }
    return res;
}

/* -- the LPs ----------------------------------------------------------------------------------- */

/* max v0 x subject to a[i] x + b[i] <= 0 and low <= x <= high; 0 where infeasible. The active row
 * (-1 for low, -2 for high) in *active. Rows whose coefficient is within LP_TINY of 0 are left out. */
static int lp1d(double v0, Py_ssize_t n, const double *a, const double *b, double low, double high,
                double *x, int *active)
{
    double lo = low, hi = high;
    int at_lo = -1, at_hi = -2;
    for (Py_ssize_t i = 0; i < n; i++) {
        if (a[i] > LP_TINY) {
            const double t = -b[i] / a[i];
            if (t < hi) {
                hi = t;
                at_hi = (int)i;
            }
        }
        else if (a[i] < -LP_TINY) {
            const double t = -b[i] / a[i];
            if (t > lo) {
                lo = t;
                at_lo = (int)i;
            }
        }
    }
    if (lo > hi)
        return 0;
    if (fabs(v0) < LP_TINY || v0 < 0) {
        *x = lo;
        *active = at_lo;
    }
    else {
        *x = hi;
        *active = at_hi;
    }
    return 1;
}

typedef struct {
    Py_ssize_t rows;    /* per stage */
    Py_ssize_t *order;  /* rows: the order the rows are taken in */
} Work;

/* Seidel's LP in (u, x): max v . (u, x) subject to a u + b x + c <= 0 (work->rows rows) and
 * low <= (u, x) <= high. warm: the two rows active at the last answer of this solver, tried first
 * (when they are two different rows); on success the active rows of this answer replace them
 * (row numbers; -1..-4 for low u, high u, low x, high x). 0 where infeasible. */
static int lp2d(const double v[2], const double *a, const double *b, const double *c,
                const double low[2], const double high[2], long warm[2], Work *work, double out[2])
{
    const Py_ssize_t rows = work->rows;
    Py_ssize_t *order = work->order;
    double opt[2];
    int active[2];
    for (int i = 0; i < 2; i++) {
        if (low[i] > high[i])
            return 0;
        if (v[i] > LP_TINY) {
            opt[i] = high[i];
            active[i] = i == 0 ? -2 : -4;
        }
        else {
            opt[i] = low[i];
            active[i] = i == 0 ? -1 : -3;
        }
    }
    if (warm[0] >= 0 && warm[0] < rows && warm[1] >= 0 && warm[1] < rows && warm[0] != warm[1]) {
        Py_ssize_t next = 2;
        order[0] = warm[1];
        order[1] = warm[0];
        for (Py_ssize_t i = 0; i < rows; i++) {
            if (i != warm[0] && i != warm[1])
                order[next++] = i;
        }
    }
    else {
        for (Py_ssize_t i = 0; i < rows; i++)
            order[i] = i;
    }
    for (Py_ssize_t k = 0; k < rows; k++) {
        const Py_ssize_t r = order[k];
        if (a[r] * opt[0] + b[r] * opt[1] + c[r] < LP_TINY)
            continue; /* the answer so far keeps this row */
        active[0] = (int)r;
        /* on the row's line: the origin's projection onto it plus t times its direction */
        const double norm2 = a[r] * a[r] + b[r] * b[r];
        const double base[2] = {-a[r] * c[r] / norm2, -b[r] * c[r] / norm2};
        const double dir[2] = {-b[r], a[r]};
        const double v_line = dir[0] * v[0] + dir[1] * v[1];
        /* the one-variable LP in t on the line: the rows taken before this one, then the bounds
         * low u, high u, low x, high x (lp1d on rows of +-1 and -+t_j, so the same comparisons
         * on t_j themselves: t_j = -(c_j + base . (a_j, b_j)) / (dir . (a_j, b_j))) */
        const double bounds[4][3] = {{-1.0, 0.0, low[0]}, {1.0, 0.0, -high[0]}, {0.0, -1.0, low[1]},
                                     {0.0, 1.0, -high[1]}};
        double t_lo = -LINE_BOUND, t_hi = LINE_BOUND;
        Py_ssize_t at_lo = -1, at_hi = -2;
        for (Py_ssize_t j = 0; j < k + 4; j++) {
            double aj, bj, cj;
            if (j < k)
                aj = a[order[j]], bj = b[order[j]], cj = c[order[j]];
            else
                aj = bounds[j - k][0], bj = bounds[j - k][1], cj = bounds[j - k][2];
            const double denom = dir[0] * aj + dir[1] * bj;
            const double rest = cj + base[1] * bj + base[0] * aj;
            if (denom > LP_TINY) {
                const double t = -rest / denom;
                if (t < t_hi)
                    t_hi = t, at_hi = j;
            }
            else if (denom < -LP_TINY) {
                const double t = -rest / denom;
                if (t > t_lo)
                    t_lo = t, at_lo = j;
            }
            else if (rest > LP_SMALL) {
                return 0; /* parallel to the line and beyond it */
            }
        }
        if (t_lo > t_hi)
            return 0;
        const int up = !(fabs(v_line) < LP_TINY || v_line < 0);
        const double t = up ? t_hi : t_lo;
        const Py_ssize_t on = up ? at_hi : at_lo;
        opt[0] = base[0] + t * dir[0];
        opt[1] = base[1] + t * dir[1];
        if (on >= 0 && on < k)
            active[1] = (int)order[on];
        else if (on >= 0 && on < k + 4)
            active[1] = (int)(k - on - 1); /* -1 .. -4: the bounds */
        else
            return 0; /* the line's own bound: does not happen on a bounded problem */
    }
    out[0] = opt[0];
    out[1] = opt[1];
    warm[0] = active[0];
    warm[1] = active[1];
    return 1;
}

/* -- the solver ------------------------------------------------------------------------------- */

typedef struct {
    Py_ssize_t n;            /* stages; n + 1 grid points */
    Py_ssize_t rows;         /* 2 + 4 m per grid point */
    double *a, *b, *c;       /* (n + 1) x rows */
    double *x_low, *x_high;  /* n + 1: the bound on x at each grid point */
    const double *delta;     /* n */
    long up[2], down[2];     /* the warm starts of the two solvers */
    double *line_b;          /* rows: b x + c at a fixed x */
    Work work;
} Solver;

/* the wrapper's solve_stagewise_optim(i, g, x_min, x_max, x_next_min, x_next_max) for g = (g0, g1)
 * and a stage i < n: the optimal (u, x), NaN where infeasible */
static void solve_stage(Solver *S, Py_ssize_t i, double g0, double g1, double x_min, double x_max,
                        double next_min, double next_max, double out[2])
{
    const Py_ssize_t rows = S->rows;
    double *a = S->a + i * rows, *b = S->b + i * rows, *c = S->c + i * rows;
    double low[2] = {-VAR_BOUND, S->x_low[i]}, high[2] = {VAR_BOUND, S->x_high[i]};
    if (!isnan(x_min))
        low[1] = low[1] > x_min ? low[1] : x_min;
    if (!isnan(x_max))
        high[1] = high[1] < x_max ? high[1] : x_max;
    if (isnan(next_min)) {
        a[0] = 0.0, b[0] = 0.0, c[0] = -1.0;
    }
    else {
        a[0] = -2 * S->delta[i], b[0] = -1.0, c[0] = next_min;
    }
    if (isnan(next_max)) {
        a[1] = 0.0, b[1] = 0.0, c[1] = -1.0;
    }
    else {
        a[1] = 2 * S->delta[i], b[1] = 1.0, c[1] = -next_max;
    }
    const double v[2] = {-g0, -g1};
    if (x_min == x_max) { /* x fixed: a one-variable LP in u */
        double *bx = S->line_b;
        for (Py_ssize_t r = 0; r < rows; r++)
            bx[r] = b[r] * x_min + c[r];
        double u;
        int active;
        if (!lp1d(v[0], rows, a, bx, low[0], high[0], &u, &active)) {
            out[0] = out[1] = NAN;
            return;
        }
        out[0] = u;
        out[1] = x_min;
        if (g1 > 0)
            S->up[0] = active;
        else
            S->down[0] = active;
        return;
    }
    if (!lp2d(v, a, b, c, low, high, g1 > 0 ? S->up : S->down, &S->work, out))
        out[0] = out[1] = NAN;
}

/* the rows of the acceleration constraints at the grid points: av = q'/a_max, bv = q''/a_max per
 * joint and the TCP (m of each per point), then the wrapper's rows */
static void fill_rows(Solver *S, const double *av, const double *bv, const double *grid, Py_ssize_t m)
{
    const Py_ssize_t n = S->n, rows = S->rows, half = 2 * m;
    for (Py_ssize_t i = 0; i <= n; i++) {
        double *ra = S->a + i * rows, *rb = S->b + i * rows, *rc = S->c + i * rows;
        const double *a_here = av + i * m, *b_here = bv + i * m;
        const double *a_next = av + (i < n ? i + 1 : n) * m, *b_next = bv + (i < n ? i + 1 : n) * m;
        const double step = i < n ? 2.0 * (grid[i + 1] - grid[i]) : 0.0;
        double row_a[64], row_b[64]; /* a2, b2 of this point: 2 m <= 64 */
        int finite = 1;
        for (Py_ssize_t j = 0; j < m; j++) {
            row_a[j] = a_here[j];
            row_b[j] = b_here[j];
            row_a[m + j] = i < n ? a_next[j] + step * b_next[j] : a_here[j];
            row_b[m + j] = b_next[j];
        }
        for (Py_ssize_t j = 0; j < half; j++)
            finite &= isfinite(row_a[j]) && isfinite(row_b[j]);
        rc[0] = rc[1] = 0.0;
        ra[0] = ra[1] = rb[0] = rb[1] = 0.0;
        for (Py_ssize_t k = 0; k < 2 * half; k++) {
            const double sign = k < half ? 1.0 : -1.0;
            const Py_ssize_t col = k < half ? k : k - half;
            double sa = 0.0, sb = 0.0;
            if (finite) { /* the product's sum: one term is +-a, the others zeros */
                sa = sa + sign * row_a[col];
                sb = sb + sign * row_b[col];
            }
            else { /* an infinity or NaN meets the zeros of F: the whole sum, in its order */
                for (Py_ssize_t l = 0; l < half; l++) {
                    const double f = l == col ? sign : sign * 0.0;
                    sa = sa + row_a[l] * f;
                    sb = sb + row_b[l] * f;
                }
            }
            ra[2 + k] = sa;
            rb[2 + k] = sb;
            rc[2 + k] = 0.0 - 1.0;
        }
    }
}

/* topp.rest_to_rest on the solver: the grid's s'^2 in xs; NOT_CONTROLLABLE or GAVE_UP (the tail
 * NaN) as it returns None or NaNs */
static int passes(Solver *S, double *lo, double *hi, double *xs)
{
    const Py_ssize_t n = S->n;
    double out[2];
    lo[n] = hi[n] = 0.0;
    for (Py_ssize_t i = n - 1; i >= 0; i--) {
        solve_stage(S, i, 1e-9, -1.0, NAN, NAN, lo[i + 1], hi[i + 1], out);
        const double x_hi = out[1];
        double x_lo = 0.0;
        if (lo[i + 1] != 0.0) {
            solve_stage(S, i, -1e-9, 1.0, NAN, NAN, lo[i + 1], hi[i + 1], out);
            x_lo = out[1];
        }
        if (x_lo < 0)
            x_lo = 0.0;
        if (isnan(x_lo) || isnan(x_hi))
            return NOT_CONTROLLABLE;
        lo[i] = x_lo;
        hi[i] = x_hi;
    }
    if (PASS_SMALL < lo[0] || hi[0] + PASS_SMALL < 0.0)
        return NOT_CONTROLLABLE;
    for (Py_ssize_t i = 0; i <= n; i++)
        xs[i] = 0.0;
    int tries = 0;
    Py_ssize_t i = 0;
    while (i < n) {
        solve_stage(S, i, -2 * S->delta[i], -1.0, xs[i], xs[i], lo[i + 1], hi[i + 1], out);
        const double u = out[0];
        if (isnan(u)) {
            if (tries < MAX_TRIES) {
                const double less = xs[i] - PASS_TINY, scaled = 0.999 * xs[i];
                xs[i] = scaled > less ? scaled : less;
                tries++;
            }
            else {
                for (Py_ssize_t j = i + 1; j <= n; j++)
                    xs[j] = NAN;
                return GAVE_UP;
            }
        }
        else {
            tries = 0;
            double x_next = xs[i] + 2 * S->delta[i] * u;
            const double less = x_next - PASS_TINY, scaled = 0.9999 * x_next;
            x_next = scaled > less ? scaled : less;
            const double above = x_next > lo[i + 1] ? x_next : lo[i + 1];
            xs[i + 1] = above < hi[i + 1] ? above : hi[i + 1];
            i++;
        }
    }
    return DONE;
}

/* -- s(t) --------------------------------------------------------------------------------------- */

/* Parametrisation's constant s'' between grid points (u, n of them) and the times of the grid
 * points (n + 1), numpy's operations: (sd1^2 - sd0^2) / (2 ds) and the running sum of
 * 2 ds / (sd0 + sd1) from 0 */
static void parametrisation(const double *grid, Py_ssize_t n, const double *sd, double *u, double *times)
{
    double sum = 0.0;
    times[0] = 0.0;
    for (Py_ssize_t i = 0; i < n; i++) {
        const double ds = grid[i + 1] - grid[i];
        u[i] = (sd[i + 1] * sd[i + 1] - sd[i] * sd[i]) / (2.0 * ds);
        const double dt = 2.0 * ds / (sd[i] + sd[i + 1]);
        sum = i == 0 ? dt : sum + dt;
        times[i + 1] = sum;
    }
    u[n] = NAN; /* (not one of them) */
}

/* numpy's maximum and minimum: NaN from either side, the second where they are equal */
static double np_max(double a, double b) { return isnan(a) || a > b ? a : b; }
static double np_min(double a, double b) { return isnan(a) || a < b ? a : b; }

/* numpy's searchsorted(a, key, side="right") - 1 clipped to [0, last]: the interval of key */
static Py_ssize_t interval_of(const double *a, Py_ssize_t n, double key, Py_ssize_t last)
{
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        const Py_ssize_t mid = lo + (hi - lo) / 2;
        if (key < a[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    const Py_ssize_t i = lo - 1;
    return i < 0 ? 0 : i > last ? last : i;
}

/* Parametrisation.at, rates_at, time_at: one of these on k points */
enum { AT = 0, RATES_AT = 1, TIME_AT = 2 };

static void evaluate(int what, const double *grid, const double *sd, const double *u, const double *times,
                     Py_ssize_t n, double scale, double scale2, const double *in, Py_ssize_t k, double *out)
{
    double *o0 = out, *o1 = out + k, *o2 = out + 2 * k;
    for (Py_ssize_t j = 0; j < k; j++) {
        if (what == AT) { /* s, s', s'' at times t */
            const double tau = in[j] / scale;
            const Py_ssize_t i = interval_of(times, n + 1, tau, n - 1);
            const double dt = tau - times[i];
            const double s = grid[i] + sd[i] * dt + 0.5 * u[i] * dt * dt;
            o0[j] = np_min(s, grid[n]);
            o1[j] = np_max(sd[i] + u[i] * dt, 0.0) / scale;
            o2[j] = u[i] / scale2;
        }
        else if (what == RATES_AT) { /* s', s'' at path positions s */
            const double s = in[j];
            const Py_ssize_t i = interval_of(grid, n + 1, s, n - 1);
            const double x = np_max(sd[i] * sd[i] + 2.0 * u[i] * (s - grid[i]), 0.0);
            o0[j] = sqrt(x) / scale;
            o1[j] = u[i] / scale2;
        }
        else { /* the time at path positions s */
            const double s = in[j];
            const Py_ssize_t i = interval_of(grid, n + 1, s, n - 1);
            const double ds = s - grid[i], v0 = sd[i], ui = u[i];
            double dt = 0.0;
            if (ds > 0) {
                if (fabs(ui) > 1e-12) {
                    const double disc = sqrt(np_max(v0 * v0 + 2.0 * ui * ds, 0.0));
                    dt = (disc - v0) / ui;
                }
                else {
                    dt = ds / np_max(v0, 1e-300);
                }
            }
            o0[j] = (times[i] + dt) * scale;
        }
    }
}

/* -- the call ----------------------------------------------------------------------------------- */

static int float_buffer(PyObject *obj, Py_buffer *view, int writable)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, view, flags) < 0)
        return -1;
    if (strcmp(view->format, "d") != 0 || view->itemsize != (Py_ssize_t)sizeof(double)) {
        PyBuffer_Release(view);
        PyErr_SetString(PyExc_TypeError, "float64 expected");
        return -1;
    }
    return 0;
}

static Py_ssize_t dim(const Py_buffer *view, int axis) { return axis < view->ndim ? view->shape[axis] : 1; }

/* rest_to_rest(c, x, extrapolate, grid, length, x_max, a_max, p_rate, p_rate_d, out) */
static PyObject *rest_to_rest(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *objs[9];
    int extrapolate;
    double length;
    if (!PyArg_ParseTuple(args, "OOpOdOOOOO", &objs[0], &objs[1], &extrapolate, &objs[2], &length, &objs[3],
                          &objs[4], &objs[5], &objs[6], &objs[7]))
        return NULL;
    enum { NB = 8 };
    Py_buffer views[NB];
    int held = 0;
    for (; held < NB; held++) {
        if (float_buffer(objs[held], &views[held], held == NB - 1) < 0)
            break;
    }
    int status = NOT_TAKEN;
    if (held < NB) { /* not arrays the kernel takes: toppra's path */
        PyErr_Clear();
        goto done;
    }
    const Py_buffer *cv = &views[0], *xv = &views[1], *gv = &views[2], *xmv = &views[3], *amv = &views[4],
                    *prv = &views[5], *pdv = &views[6], *ov = &views[7];
    const Py_ssize_t k = dim(cv, 0), intervals = dim(cv, 1), dof = cv->ndim == 3 ? cv->shape[2] : 0;
    const Py_ssize_t points = gv->ndim == 1 ? gv->shape[0] : 0, m = dof + 1;
    if (cv->ndim != 3 || xv->ndim != 1 || xv->shape[0] != intervals + 1 || intervals < 1 || k < 1 || dof < 1 ||
        2 * m > 64 || points < 2 || xmv->ndim != 1 || xmv->shape[0] != points || amv->ndim != 2 ||
        amv->shape[0] != points || amv->shape[1] != m || prv->ndim != 1 || prv->shape[0] != points ||
        pdv->ndim != 1 || pdv->shape[0] != points || ov->ndim != 2 || ov->shape[0] != 3 || ov->shape[1] != points)
        goto done;
    const double *c = cv->buf, *x = xv->buf, *grid = gv->buf, *x_max = xmv->buf, *a_max = amv->buf,
                 *p_rate = prv->buf, *p_rate_d = pdv->buf;
    double *sd = ov->buf;
    const Py_ssize_t n = points - 1;
    if (grid[0] != 0.0 || grid[n] != length) {
        status = BAD_GRID;
        goto done;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        if (grid[i + 1] - grid[i] <= 0.0) {
            status = BAD_GRID;
            goto done;
        }
    }
    const Py_ssize_t rows = 2 + 4 * m;
    /* one block: a, b, c (points x rows each), av, bv (points x m), x bounds, deltas, lo, hi, xs,
     * the line's b */
    const size_t doubles = (size_t)(3 * points * rows + 2 * points * m + 2 * points + n + 3 * points + rows);
    double *block = malloc(doubles * sizeof(double));
    Py_ssize_t *order = malloc((size_t)rows * sizeof(Py_ssize_t));
    if (block == NULL || order == NULL) {
        free(block);
        free(order);
        PyErr_NoMemory();
        for (int i = 0; i < NB; i++)
            PyBuffer_Release(&views[i]);
        return NULL;
    }
    Solver S;
    double *p = block;
    S.n = n;
    S.rows = rows;
    S.a = p, p += points * rows;
    S.b = p, p += points * rows;
    S.c = p, p += points * rows;
    double *av = p;
    p += points * m;
    double *bv = p;
    p += points * m;
    S.x_low = p, p += points;
    S.x_high = p, p += points;
    double *delta = p;
    p += n;
    double *lo = p;
    p += points;
    double *hi = p;
    p += points;
    double *xs = p;
    p += points;
    S.line_b = p, p += rows;
    S.work.rows = rows;
    S.work.order = order;
    S.delta = delta;
    S.up[0] = S.up[1] = S.down[0] = S.down[1] = 0;

    Py_BEGIN_ALLOW_THREADS
    /* the path's derivatives at the grid points, divided by the acceleration limits (times 1 / a_max) */
    for (Py_ssize_t i = 0; i <= n; i++) {
        const Py_ssize_t at = find_interval(x, intervals + 1, grid[i], extrapolate);
        const double s = at >= 0 ? grid[i] - x[at] : NAN;
        for (Py_ssize_t j = 0; j < m; j++) {
            double d1, d2;
            if (j < dof && at >= 0) {
                const double *coef = c + at * dof + j;
                d1 = poly_derivative(coef, k, intervals * dof, s, 1);
                d2 = poly_derivative(coef, k, intervals * dof, s, 2);
            }
            else if (j < dof) {
                d1 = d2 = NAN;
            }
            else {
                d1 = p_rate[i], d2 = p_rate_d[i];
            }
            const double scale = 1.0 / a_max[i * m + j];
            av[i * m + j] = d1 * scale;
            bv[i * m + j] = d2 * scale;
        }
        /* the speed bound: 0 <= x <= x_max within the wrapper's bounds */
        S.x_low[i] = -VAR_BOUND > 0.0 ? -VAR_BOUND : 0.0;
        S.x_high[i] = VAR_BOUND < x_max[i] ? VAR_BOUND : x_max[i];
    }
    for (Py_ssize_t i = 0; i < n; i++)
        delta[i] = grid[i + 1] - grid[i];
    fill_rows(&S, av, bv, grid, m);
    status = passes(&S, lo, hi, xs);
    if (status != NOT_CONTROLLABLE) {
        for (Py_ssize_t i = 0; i <= n; i++)
            sd[i] = sqrt(xs[i]);
    }
    if (status == DONE) /* and Parametrisation's u and times from them */
        parametrisation(grid, n, sd, sd + points, sd + 2 * points);
    Py_END_ALLOW_THREADS
    free(block);
    free(order);
done:
    for (int i = 0; i < held; i++)
        PyBuffer_Release(&views[i]);
    return PyLong_FromLong(status);
}

/* evaluate(what, grid, sd, u, times, scale, scale2, points, out): AT, RATES_AT or TIME_AT at the
 * points into the rows of out ((3, k), (2, k) or (1, k)); False where the arrays are not ones the
 * kernel takes (then the caller runs numpy) */
static PyObject *evaluate_call(PyObject *self, PyObject *args)
{
    (void)self;
    int what;
    double scale, scale2;
    PyObject *objs[6];
    if (!PyArg_ParseTuple(args, "iOOOOddOO", &what, &objs[0], &objs[1], &objs[2], &objs[3], &scale, &scale2,
                          &objs[4], &objs[5]))
        return NULL;
    Py_buffer views[6];
    int held = 0;
    for (; held < 6; held++) {
        if (float_buffer(objs[held], &views[held], held == 5) < 0)
            break;
    }
    int ok = 0;
    if (held < 6) {
        PyErr_Clear();
        goto done;
    }
    const Py_ssize_t points = views[0].len / (Py_ssize_t)sizeof(double), n = points - 1;
    const Py_ssize_t k = views[4].len / (Py_ssize_t)sizeof(double);
    const Py_ssize_t rows = what == AT ? 3 : what == RATES_AT ? 2 : 1;
    if (what < AT || what > TIME_AT || n < 1 || views[1].len != views[0].len || views[2].len < n * (Py_ssize_t)sizeof(double) ||
        views[3].len != views[0].len || views[5].len != rows * k * (Py_ssize_t)sizeof(double))
        goto done;
    evaluate(what, views[0].buf, views[1].buf, views[2].buf, views[3].buf, n, scale, scale2, views[4].buf, k,
             views[5].buf);
    ok = 1;
done:
    for (int i = 0; i < held; i++)
        PyBuffer_Release(&views[i]);
    return PyBool_FromLong(ok);
}

static PyMethodDef methods[] = {
    {"rest_to_rest", rest_to_rest, METH_VARARGS,
     "rest_to_rest(c, x, extrapolate, grid, length, x_max, a_max, p_rate, p_rate_d, out): topp.parametrise's "
     "grid velocities s' into out[0] (and, when done, Parametrisation's u and times into out[1, :-1] and "
     "out[2]); 0 done, 1 not controllable, 2 the forward pass gave up (NaNs), 3 a bad grid, 4 arrays the "
     "kernel does not take."},
    {"evaluate", evaluate_call, METH_VARARGS,
     "evaluate(what, grid, sd, u, times, scale, scale2, points, out): Parametrisation.at (0), rates_at (1) "
     "or time_at (2) into the rows of out; False where the arrays are not ones the kernel takes."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_toppkernel",
                                    "The compiled rest-to-rest parametrisation of olp.motion.topp (issue 15).",
                                    -1, methods, NULL, NULL, NULL, NULL};

/* the tolerances, for the tests (they hold them to toppra's) */
static int add_constants(PyObject *mod)
{
    const struct { const char *name; double value; } constants[] = {
        {"LP_TINY", LP_TINY}, {"LP_SMALL", LP_SMALL}, {"VAR_BOUND", VAR_BOUND}, {"LINE_BOUND", LINE_BOUND},
        {"TINY", PASS_TINY}, {"SMALL", PASS_SMALL}, {"MAX_TRIES", MAX_TRIES},
    };
    for (size_t i = 0; i < sizeof constants / sizeof constants[0]; i++) {
        PyObject *value = PyFloat_FromDouble(constants[i].value);
        if (value == NULL || PyModule_AddObject(mod, constants[i].name, value) < 0) {
            Py_XDECREF(value);
            return -1;
        }
    }
    return 0;
}

PyMODINIT_FUNC PyInit__toppkernel(void)
{
    PyObject *mod = PyModule_Create(&module);
    if (mod != NULL && add_constants(mod) < 0)
        Py_CLEAR(mod);
    return mod;
}
