/* The compiled state step of olp.sim.sweep (issue 15): at one state of a sweep phase, what
 * _Sweeper._phase's loop does in Python for the pairs due there when they are few (at most FEW):
 *
 *  - which pairs are due (or nearly: measured early by the fraction EARLY of their period) and
 *    not waiting for the next phase (`left` NaN): the loop's `soon` mask;
 *  - their box gaps, as PhaseBoxes.few_gaps works them out: fixed boxes as kept, a robot link's
 *    box from PyBullet (getAABB, called back once per link and state), a carried body's box around
 *    its ball with the flange's rotation from its quaternion; per pair the least squared gap over
 *    its rows, then its square root (pow(x, 0.5), as Python's x ** 0.5);
 *  - the pairs their boxes show clear beyond their reach and margin (_update_few's test): last
 *    measured now, and their due times from their cumulative motion bounds (_Sweeper._dues: the
 *    state's place between its samples, a binary search as bisect_left's, linear between samples),
 *    or, past the phase's last sample, the budget left there.
 *
 *  - the other pairs measured, as _Sweeper._measure does (PyBullet's getClosestPoints, called back,
 *    to the pair's reach; the nearest row, its distance with PyBullet's margins taken off; the
 *    reach for next time), and those clear before and still clear after (_Sweeper._update's
 *    usual case): last measured now, due when their bound reaches the margin (_Sweeper._due).
 *
 * It returns the pairs left, with what their measures gave, for _Sweeper._settle (a pair coming
 * near or into contact, or near or in contact before: episodes are Python objects), or None when
 * more than FEW pairs are due or the state is not between two of the phase's samples (the Python
 * code then does the state). The same
 * operations in the same order as the Python code, which stays the reference: tests/sim/
 * test_sweep_native.py holds the two equal. Build with -ffp-contract=off (no fused multiply-add).
 *
 * No numpy C API: arrays come in through the buffer protocol (C-contiguous float64 or int64) and
 * are held while the Phase object lives.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

enum { KIND_FIXED = 0, KIND_LINK = 1, KIND_CARRIED = 2 };
enum { CLEAR = 0 };

/* the buffers a Phase holds, in the order the constructor takes them */
enum {
    B_BOXES,   /* (rows, 6) float64: lo x y z, hi x y z; the moving rows are scratch */
    B_KINDS,   /* (rows,) int64: KIND_* */
    B_CENTRES, /* (rows, 3) float64: a carried row's ball centre in the flange frame */
    B_RADII,   /* (rows,) float64: its radius */
    B_PSTART,  /* (pairs + 1,) int64: pair k's entries pstart[k] .. pstart[k + 1] */
    B_EROW,    /* (entries,) int64: an entry's row of a */
    B_ESTART,  /* (entries + 1,) int64: its rows of b, bstart[e] .. bstart[e + 1] of brows */
    B_BROWS,   /* int64 */
    B_DUE,     /* (pairs,) float64, written */
    B_LAST,    /* (pairs,) float64, written */
    B_LEFT,    /* (pairs,) float64, written */
    B_REACH,   /* (pairs,) float64 */
    B_STATUS,  /* (pairs,) int64 */
    B_MARGIN,  /* (pairs,) float64 */
    B_MATRIX,  /* (bound rows, samples of the phase) float64: cumulative motion bounds */
    B_ROW,     /* (pairs,) int64: pair k's row of the matrix */
    B_TIMES,   /* (samples of the path,) float64 */
    B_IDS,     /* (pairs, 4) int64: PyBullet's body a, body b, link a, link b */
    B_CONTACT, /* (pairs,) float64: nearer is contact */
    B_MAXREACH, B_BEYOND, B_MINREACH, /* (pairs,) float64: _measure's reach rule */
    B_TALLY,   /* (1,) int64, written: distance queries made */
    NB
};

typedef struct {
    PyObject_HEAD
    Py_buffer views[NB];
    int held; /* how many views are held */
    PyObject *link_args; /* list: per row, (uid, index) for getAABB, or None */
    PyObject *aabb;      /* PyBullet's getAABB */
    PyObject *kwargs;    /* its keyword arguments (the client) */
    PyObject *closest;   /* PyBullet's getClosestPoints */
    double margin2;      /* twice PyBullet's collision margin */
    Py_ssize_t rows, pairs, samples, width, i0, i1;
    double early, late; /* soon: late * due + early * last <= now */
    double min_motion;
    Py_ssize_t few;
    unsigned char *fetched; /* per row: its box is the state's (moving rows, per step) */
    Py_ssize_t *ks;         /* scratch: the pairs due */
    double *gaps;           /* scratch: their gaps */
} PhaseObject;

#define F64(self, b) ((double *)(self)->views[b].buf)
#define I64(self, b) ((int64_t *)(self)->views[b].buf)

static void phase_dealloc(PhaseObject *self)
{
    for (int i = 0; i < self->held; i++)
        PyBuffer_Release(&self->views[i]);
    Py_XDECREF(self->link_args);
    Py_XDECREF(self->aabb);
    Py_XDECREF(self->kwargs);
    Py_XDECREF(self->closest);
    PyMem_Free(self->fetched);
    PyMem_Free(self->ks);
    PyMem_Free(self->gaps);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static const char *const NAMES[NB] = {"boxes", "kinds", "centres", "radii", "pstart", "erow", "estart", "brows",
                                      "due", "last", "left", "reach", "status", "margin", "matrix", "row", "times",
                                      "ids", "contact", "max_reach", "beyond", "min_reach", "tally"};

static int is_int(int b)
{
    return b == B_KINDS || b == B_PSTART || b == B_EROW || b == B_ESTART || b == B_BROWS || b == B_STATUS ||
           b == B_ROW || b == B_IDS || b == B_TALLY;
}

static int is_written(int b)
{
    return b == B_BOXES || b == B_DUE || b == B_LAST || b == B_LEFT || b == B_REACH || b == B_TALLY;
}

static Py_ssize_t length(const Py_buffer *view) { return view->len / view->itemsize; }

static int phase_init(PhaseObject *self, PyObject *args, PyObject *kw)
{
    PyObject *objs[NB], *link_args, *aabb, *kwargs, *closest;
    Py_ssize_t i0, i1, few;
    double early, min_motion, margin;
    (void)kw;
    if (self->held) {
        PyErr_SetString(PyExc_TypeError, "Phase is made once");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "(OOOOOOOOOOOOOOOOOOOOOOO)OOOOnnddnd", &objs[0], &objs[1], &objs[2], &objs[3],
                          &objs[4], &objs[5], &objs[6], &objs[7], &objs[8], &objs[9], &objs[10], &objs[11],
                          &objs[12], &objs[13], &objs[14], &objs[15], &objs[16], &objs[17], &objs[18], &objs[19],
                          &objs[20], &objs[21], &objs[22], &link_args, &aabb, &closest, &kwargs, &i0, &i1, &early,
                          &min_motion, &few, &margin))
        return -1;
    for (int b = 0; b < NB; b++) {
        int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (is_written(b) ? PyBUF_WRITABLE : 0);
        int wanted = PyObject_GetBuffer(objs[b], &self->views[b], flags) == 0;
        if (wanted) {
            self->held = b + 1;
            const char *format = self->views[b].format;
            wanted = is_int(b) ? (format && (!strcmp(format, "l") || !strcmp(format, "q"))) &&
                                     self->views[b].itemsize == 8
                               : format && !strcmp(format, "d");
        } else {
            PyErr_Clear();
        }
        if (!wanted) {
            PyErr_Format(PyExc_TypeError, "Phase: %s must be a C-contiguous%s %s array", NAMES[b],
                         is_written(b) ? " writable" : "", is_int(b) ? "int64" : "float64");
            return -1;
        }
    }
    if (!PyList_Check(link_args) || !PyDict_Check(kwargs) || !PyCallable_Check(aabb) || !PyCallable_Check(closest)) {
        PyErr_SetString(PyExc_TypeError, "Phase: link_args a list, aabb and closest callable, kwargs a dict");
        return -1;
    }
    self->rows = length(&self->views[B_KINDS]);
    self->pairs = length(&self->views[B_DUE]);
    self->samples = length(&self->views[B_TIMES]);
    self->width = i1 - i0 + 1;
    const Py_ssize_t entries = length(&self->views[B_EROW]);
    int ok = length(&self->views[B_BOXES]) == 6 * self->rows && length(&self->views[B_CENTRES]) == 3 * self->rows &&
             length(&self->views[B_RADII]) == self->rows && PyList_GET_SIZE(link_args) == self->rows &&
             length(&self->views[B_PSTART]) == self->pairs + 1 && length(&self->views[B_ESTART]) == entries + 1 &&
             length(&self->views[B_LAST]) == self->pairs && length(&self->views[B_LEFT]) == self->pairs &&
             length(&self->views[B_REACH]) == self->pairs && length(&self->views[B_STATUS]) == self->pairs &&
             length(&self->views[B_MARGIN]) == self->pairs && length(&self->views[B_ROW]) == self->pairs &&
             length(&self->views[B_IDS]) == 4 * self->pairs && length(&self->views[B_CONTACT]) == self->pairs &&
             length(&self->views[B_MAXREACH]) == self->pairs && length(&self->views[B_BEYOND]) == self->pairs &&
             length(&self->views[B_MINREACH]) == self->pairs && length(&self->views[B_TALLY]) == 1 &&
             0 <= i0 && i0 < i1 && i1 < self->samples && few >= 0;
    const Py_ssize_t nrows = ok ? length(&self->views[B_MATRIX]) / self->width : 0;
    ok = ok && length(&self->views[B_MATRIX]) == nrows * self->width;
    /* every index the step follows stays within its array */
    for (Py_ssize_t k = 0; ok && k <= self->pairs; k++) {
        const int64_t s = I64(self, B_PSTART)[k];
        ok = s >= 0 && s <= entries && (k == 0 || s >= I64(self, B_PSTART)[k - 1]);
        if (ok && k < self->pairs)
            ok = I64(self, B_ROW)[k] >= 0 && I64(self, B_ROW)[k] < nrows;
    }
    for (Py_ssize_t e = 0; ok && e <= entries; e++) {
        const int64_t s = I64(self, B_ESTART)[e];
        ok = s >= 0 && s <= length(&self->views[B_BROWS]) && (e == 0 || s >= I64(self, B_ESTART)[e - 1]);
        if (ok && e < entries)
            ok = I64(self, B_EROW)[e] >= 0 && I64(self, B_EROW)[e] < self->rows;
    }
    for (Py_ssize_t i = 0; ok && i < length(&self->views[B_BROWS]); i++)
        ok = I64(self, B_BROWS)[i] >= 0 && I64(self, B_BROWS)[i] < self->rows;
    for (Py_ssize_t r = 0; ok && r < self->rows; r++) {
        const int64_t kind = I64(self, B_KINDS)[r];
        ok = kind == KIND_FIXED || kind == KIND_CARRIED || (kind == KIND_LINK && PyTuple_Check(PyList_GET_ITEM(link_args, r)));
    }
    if (!ok) {
        PyErr_SetString(PyExc_ValueError, "Phase: arrays of mismatched lengths or indices out of range");
        return -1;
    }
    Py_INCREF(link_args);
    Py_INCREF(aabb);
    Py_INCREF(kwargs);
    Py_INCREF(closest);
    self->closest = closest;
    self->margin2 = 2 * margin;
    self->link_args = link_args;
    self->aabb = aabb;
    self->kwargs = kwargs;
    self->i0 = i0;
    self->i1 = i1;
    self->early = early;
    self->late = 1.0 - early;
    self->min_motion = min_motion;
    self->few = few;
    self->fetched = PyMem_Calloc(self->rows + 1, 1);
    self->ks = PyMem_Calloc(few + 1, sizeof(Py_ssize_t));
    self->gaps = PyMem_Calloc(few + 1, sizeof(double));
    if (!self->fetched || !self->ks || !self->gaps) {
        PyErr_NoMemory();
        return -1;
    }
    return 0;
}

/* n floats of a sequence into out */
static int numbers(PyObject *seq, double *out, Py_ssize_t n, const char *what)
{
    PyObject *fast = PySequence_Fast(seq, what);
    if (!fast)
        return -1;
    int bad = PySequence_Fast_GET_SIZE(fast) != n;
    if (bad)
        PyErr_Format(PyExc_ValueError, "%s (%zd numbers)", what, n);
    for (Py_ssize_t i = 0; !bad && i < n; i++) {
        out[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(fast, i));
        bad = out[i] == -1.0 && PyErr_Occurred();
    }
    Py_DECREF(fast);
    return bad ? -1 : 0;
}

/* the rotation of few_gaps' carried boxes, from the flange quaternion (x, y, z, w) */
static void rotation_of(const double *q, double r[3][3])
{
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    r[0][0] = 1 - 2 * (y * y + z * z);
    r[0][1] = 2 * (x * y - z * w);
    r[0][2] = 2 * (x * z + y * w);
    r[1][0] = 2 * (x * y + z * w);
    r[1][1] = 1 - 2 * (x * x + z * z);
    r[1][2] = 2 * (y * z - x * w);
    r[2][0] = 2 * (x * z - y * w);
    r[2][1] = 2 * (y * z + x * w);
    r[2][2] = 1 - 2 * (x * x + y * y);
}

/* row r's box where the world is now (moving rows once per step) */
static const double *box_of(PhaseObject *self, Py_ssize_t r, const double *position, const double *quaternion,
                            double rotation[3][3], int *rotated)
{
    double *box = F64(self, B_BOXES) + 6 * r;
    const int64_t kind = I64(self, B_KINDS)[r];
    if (kind == KIND_FIXED || self->fetched[r])
        return box;
    if (kind == KIND_LINK) {
        PyObject *found = PyObject_Call(self->aabb, PyList_GET_ITEM(self->link_args, r), self->kwargs);
        if (!found)
            return NULL;
        PyObject *fast = PySequence_Fast(found, "getAABB must give (lo, hi)");
        Py_DECREF(found);
        if (!fast)
            return NULL;
        int bad = PySequence_Fast_GET_SIZE(fast) != 2;
        if (bad)
            PyErr_SetString(PyExc_ValueError, "getAABB must give (lo, hi)");
        bad = bad || numbers(PySequence_Fast_GET_ITEM(fast, 0), box, 3, "a box corner must be a sequence") < 0 ||
              numbers(PySequence_Fast_GET_ITEM(fast, 1), box + 3, 3, "a box corner must be a sequence") < 0;
        Py_DECREF(fast);
        if (bad)
            return NULL;
    } else {
        if (!*rotated) {
            rotation_of(quaternion, rotation);
            *rotated = 1;
        }
        const double *c = F64(self, B_CENTRES) + 3 * r, radius = F64(self, B_RADII)[r];
        const double cx = c[0], cy = c[1], cz = c[2];
        const double x = rotation[0][0] * cx + rotation[0][1] * cy + rotation[0][2] * cz + position[0];
        const double y = rotation[1][0] * cx + rotation[1][1] * cy + rotation[1][2] * cz + position[1];
        const double z = rotation[2][0] * cx + rotation[2][1] * cy + rotation[2][2] * cz + position[2];
        box[0] = x - radius;
        box[1] = y - radius;
        box[2] = z - radius;
        box[3] = x + radius;
        box[4] = y + radius;
        box[5] = z + radius;
    }
    self->fetched[r] = 1;
    return box;
}

/* the least squared gap of pair k's rows (NaN: the pair has none) */
static int pair_gap(PhaseObject *self, Py_ssize_t k, const double *position, const double *quaternion,
                    double rotation[3][3], int *rotated, double *out)
{
    const int64_t *pstart = I64(self, B_PSTART), *erow = I64(self, B_EROW), *estart = I64(self, B_ESTART),
                  *brows = I64(self, B_BROWS);
    double least = NAN;
    int any = 0;
    for (int64_t e = pstart[k]; e < pstart[k + 1]; e++) {
        const double *a = box_of(self, erow[e], position, quaternion, rotation, rotated);
        if (!a)
            return -1;
        const double ax = a[0], ay = a[1], az = a[2], bx = a[3], by = a[4], bz = a[5];
        for (int64_t i = estart[e]; i < estart[e + 1]; i++) {
            const double *b = box_of(self, brows[i], position, quaternion, rotation, rotated);
            if (!b)
                return -1;
            const double cx = b[0], cy = b[1], cz = b[2], dx = b[3], dy = b[4], dz = b[5];
            double gx = cx - bx, gy = cy - by, gz = cz - bz;
            if (ax - dx > gx)
                gx = ax - dx;
            if (ay - dy > gy)
                gy = ay - dy;
            if (az - dz > gz)
                gz = az - dz;
            const double squared = (gx > 0.0 ? gx * gx : 0.0) + (gy > 0.0 ? gy * gy : 0.0) + (gz > 0.0 ? gz * gz : 0.0);
            if (!any || squared < least)
                least = squared;
            any = 1;
        }
    }
    if (!any) {
        PyErr_Format(PyExc_ValueError, "pair %zd has no boxes", k);
        return -1;
    }
    *out = pow(least, 0.5);
    return 0;
}

/* Python's max(value, low) then min(value, high) */
static double clamped(double value, double low, double high)
{
    if (low > value)
        value = low;
    if (high < value)
        value = high;
    return value;
}

/* _Sweeper._measure of pair k (its box gap known): the clearance and, when PyBullet was asked and
 * answered, its nearest row's point on a (a new reference; else NULL with *point_none set) */
static int measure(PhaseObject *self, Py_ssize_t k, double gap, double *distance, PyObject **point)
{
    double *reach = F64(self, B_REACH);
    const double r = reach[k], max_reach = F64(self, B_MAXREACH)[k];
    *point = NULL;
    if (gap >= r) { /* their boxes say enough */
        *distance = gap;
        return 0;
    }
    const int64_t *ids = I64(self, B_IDS) + 4 * k;
    PyObject *args = Py_BuildValue("(LLdLL)", (long long)ids[0], (long long)ids[1], r - self->margin2,
                                   (long long)ids[2], (long long)ids[3]);
    if (!args)
        return -1;
    PyObject *rows = PyObject_Call(self->closest, args, self->kwargs);
    Py_DECREF(args);
    if (!rows)
        return -1;
    I64(self, B_TALLY)[0] += 1;
    PyObject *fast = PySequence_Fast(rows, "getClosestPoints must give a sequence of rows");
    Py_DECREF(rows);
    if (!fast)
        return -1;
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(fast);
    if (n == 0) {
        Py_DECREF(fast);
        const double twice = 2.0 * r;
        reach[k] = max_reach < twice ? max_reach : twice;
        *distance = r;
        return 0;
    }
    PyObject *best = NULL;
    double least = 0.0;
    for (Py_ssize_t i = 0; i < n; i++) { /* min(rows, key=row[8]): the first of the least */
        PyObject *row = PySequence_Fast_GET_ITEM(fast, i);
        PyObject *item = PySequence_GetItem(row, 8);
        if (!item) {
            Py_DECREF(fast);
            return -1;
        }
        const double d = PyFloat_AsDouble(item);
        Py_DECREF(item);
        if (d == -1.0 && PyErr_Occurred()) {
            Py_DECREF(fast);
            return -1;
        }
        if (!best || d < least) {
            best = row;
            least = d;
        }
    }
    *point = PySequence_GetItem(best, 5);
    Py_DECREF(fast);
    if (!*point)
        return -1;
    *distance = least + self->margin2;
    reach[k] = clamped(*distance + F64(self, B_BEYOND)[k], F64(self, B_MINREACH)[k], max_reach);
    return 0;
}

/* bisect_left(a, x, lo, hi): the first index from lo on whose value is not below x */
static Py_ssize_t bisect_left(const double *a, double x, Py_ssize_t lo, Py_ssize_t hi)
{
    while (lo < hi) {
        const Py_ssize_t mid = (lo + hi) / 2;
        if (a[mid] < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* The due time of pair k after `budget` (m) from `now` (samples j - 1, j around it), or past the
 * phase's last sample the budget left there: _Sweeper._due, or with `in_phase` _Sweeper._dues (the
 * same arithmetic; they differ only where a search ended at the phase's first sample, which a
 * positive budget never lets happen: index -1 is then the last of the phase's samples for _dues,
 * the sample before the phase for _due) */
static void due_of(PhaseObject *self, Py_ssize_t k, double now, Py_ssize_t j, double budget, int in_phase)
{
    const double *times = F64(self, B_TIMES), *cumulative = F64(self, B_MATRIX) + I64(self, B_ROW)[k] * self->width;
    const Py_ssize_t n = self->width, i0 = self->i0;
    const double t0 = times[j - 1], t1 = times[j];
    const double s = t1 <= t0 ? 0.0 : clamped((now - t0) / (t1 - t0), 0.0, 1.0);
    j -= i0;
    const double c0 = cumulative[j - 1];
    const double target = c0 + s * (cumulative[j] - c0) + budget;
    const Py_ssize_t i = bisect_left(cumulative, target, j - 1, n);
    if (i >= n) { /* not within the phase: the next one goes on with what is left */
        F64(self, B_LEFT)[k] = target - cumulative[n - 1];
        F64(self, B_DUE)[k] = times[self->i1];
        return;
    }
    F64(self, B_LEFT)[k] = NAN;
    const Py_ssize_t below = i >= 1 ? i0 + i - 1 : in_phase ? i0 + n - 1 : i0 - 1 >= 0 ? i0 - 1 : self->samples - 1;
    const double w0 = cumulative[i >= 1 ? i - 1 : n - 1], w1 = cumulative[i], a = times[below];
    const double frac = in_phase ? (w1 > w0 ? (target - w0) / (w1 - w0) : 0.0)  /* (their own tests) */
                                 : (w1 <= w0 ? 0.0 : (target - w0) / (w1 - w0));
    const double when = a + frac * (times[i0 + i] - a);
    F64(self, B_DUE)[k] = when > now ? when : now;
}

/* pair k measured at the state `now` (its box gap known): clear before and still clear, due again
 * here (_update's usual case); else (k, distance, point) appended to `slow` for _settle */
static int measured(PhaseObject *self, Py_ssize_t k, double gap, double now, Py_ssize_t j, PyObject *slow)
{
    double distance;
    PyObject *point;
    if (measure(self, k, gap, &distance, &point) < 0)
        return -1;
    const double margin = F64(self, B_MARGIN)[k];
    if (I64(self, B_STATUS)[k] == CLEAR && !(distance < F64(self, B_CONTACT)[k]) && !(distance < margin)) {
        Py_XDECREF(point);
        F64(self, B_LAST)[k] = now;
        double budget = distance - margin;
        if (self->min_motion > budget)
            budget = self->min_motion;
        due_of(self, k, now, j, budget, 0);
        return 0;
    }
    PyObject *item = Py_BuildValue("(ndO)", k, distance, point ? point : Py_None);
    Py_XDECREF(point);
    const int appended = item ? PyList_Append(slow, item) : -1;
    Py_XDECREF(item);
    return appended;
}

/* step(now, j, position, quaternion): the state at `now` (path samples j - 1, j around it) */
static PyObject *phase_step(PhaseObject *self, PyObject *args)
{
    double now, position[3], quaternion[4];
    Py_ssize_t j;
    PyObject *where, *turn;
    if (!PyArg_ParseTuple(args, "dnOO", &now, &j, &where, &turn))
        return NULL;
    if (j < self->i0 + 1 || j > self->i1)
        Py_RETURN_NONE; /* not within the phase's samples: the Python code says what happens */
    double *due = F64(self, B_DUE), *last = F64(self, B_LAST), *left = F64(self, B_LEFT);
    /* the pairs due now or soon */
    Py_ssize_t count = 0;
    for (Py_ssize_t k = 0; k < self->pairs; k++) {
        if (self->late * due[k] + self->early * last[k] <= now && isnan(left[k])) {
            if (count == self->few)
                Py_RETURN_NONE; /* more than a few: the numpy path */
            self->ks[count++] = k;
        }
    }
    PyObject *slow = PyList_New(0);
    if (!slow || !count)
        return slow;
    if (numbers(where, position, 3, "the flange position must be a sequence") < 0 ||
        numbers(turn, quaternion, 4, "the flange quaternion must be a sequence") < 0)
        goto fail;
    memset(self->fetched, 0, self->rows);
    double rotation[3][3];
    int rotated = 0;
    for (Py_ssize_t i = 0; i < count; i++)
        if (pair_gap(self, self->ks[i], position, quaternion, rotation, &rotated, &self->gaps[i]) < 0)
            goto fail;
    const double *reach = F64(self, B_REACH), *margin = F64(self, B_MARGIN);
    const int64_t *status = I64(self, B_STATUS);
    for (Py_ssize_t i = 0; i < count; i++) {
        const Py_ssize_t k = self->ks[i];
        const double gap = self->gaps[i];
        if (!(status[k] == CLEAR && gap >= reach[k] && gap >= margin[k])) {
            if (measured(self, k, gap, now, j, slow) < 0)
                goto fail;
            continue;
        }
        double budget = gap - margin[k];
        if (self->min_motion > budget)
            budget = self->min_motion;
        last[k] = now;
        due_of(self, k, now, j, budget, 1);
    }
    return slow;
fail:
    Py_DECREF(slow);
    return NULL;
}

/* an int64 or float64 vector argument: its buffer (release it), or -1 with TypeError */
static int vector(PyObject *obj, Py_buffer *view, int integer, const char *name)
{
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s must be a C-contiguous %s array", name, integer ? "int64" : "float64");
        return -1;
    }
    const char *format = view->format;
    const int wanted = integer ? format && (!strcmp(format, "l") || !strcmp(format, "q")) && view->itemsize == 8
                               : format && !strcmp(format, "d");
    if (!wanted) {
        PyBuffer_Release(view);
        PyErr_Format(PyExc_TypeError, "%s must be a C-contiguous %s array", name, integer ? "int64" : "float64");
        return -1;
    }
    return 0;
}

/* settle(ks, gaps, now, j, batch): _update_many of many pairs ks (their box gaps known) at the state
 * `now`, as step does a few: the clear ones their boxes show clear last measured now and due again
 * (_dues), or, `batch` of them or more, given back for _due_many; the others measured, the clear
 * and still clear due again. -> ([(pair, distance, point), ...] to settle, the clear ones' pairs or
 * None, their budgets or None), or None if the state is not between two of the phase's samples. */
static PyObject *phase_settle(PhaseObject *self, PyObject *args)
{
    PyObject *ks_obj, *gaps_obj;
    double now;
    Py_ssize_t j, batch;
    if (!PyArg_ParseTuple(args, "OOdnn", &ks_obj, &gaps_obj, &now, &j, &batch))
        return NULL;
    if (j < self->i0 + 1 || j > self->i1)
        Py_RETURN_NONE;
    Py_buffer kv, gv;
    if (vector(ks_obj, &kv, 1, "ks") < 0)
        return NULL;
    if (vector(gaps_obj, &gv, 0, "gaps") < 0) {
        PyBuffer_Release(&kv);
        return NULL;
    }
    const Py_ssize_t m = kv.len / 8;
    const int64_t *ks = kv.buf;
    const double *gaps = gv.buf;
    PyObject *slow = NULL, *out = NULL;
    Py_ssize_t *fast = NULL;
    double *budgets = NULL;
    int ok = gv.len / 8 == m;
    for (Py_ssize_t i = 0; ok && i < m; i++)
        ok = ks[i] >= 0 && ks[i] < self->pairs;
    if (!ok) {
        PyErr_SetString(PyExc_ValueError, "settle: ks and gaps of different lengths, or a pair out of range");
        goto done;
    }
    fast = PyMem_Calloc(m + 1, sizeof(Py_ssize_t));
    budgets = PyMem_Calloc(m + 1, sizeof(double));
    slow = PyList_New(0);
    if (!fast || !budgets || !slow) {
        if (!PyErr_Occurred())
            PyErr_NoMemory();
        goto done;
    }
    double *last = F64(self, B_LAST);
    const double *reach = F64(self, B_REACH), *margin = F64(self, B_MARGIN);
    const int64_t *status = I64(self, B_STATUS);
    Py_ssize_t nf = 0;
    for (Py_ssize_t i = 0; i < m; i++) {
        const Py_ssize_t k = ks[i];
        const double gap = gaps[i];
        if (status[k] == CLEAR && gap >= reach[k] && gap >= margin[k]) {
            double budget = gap - margin[k];
            if (self->min_motion > budget)
                budget = self->min_motion;
            fast[nf] = k;
            budgets[nf++] = budget;
            continue;
        }
        if (measured(self, k, gap, now, j, slow) < 0)
            goto done;
    }
    if (nf >= batch) { /* many: numpy's search (_due_many) */
        PyObject *pairs = PyList_New(nf), *left = PyList_New(nf);
        for (Py_ssize_t i = 0; pairs && left && i < nf; i++) {
            PyObject *a = PyLong_FromSsize_t(fast[i]), *b = PyFloat_FromDouble(budgets[i]);
            if (!a || !b) {
                Py_XDECREF(a);
                Py_XDECREF(b);
                Py_CLEAR(pairs);
                break;
            }
            PyList_SET_ITEM(pairs, i, a);
            PyList_SET_ITEM(left, i, b);
        }
        if (pairs && left)
            out = PyTuple_Pack(3, slow, pairs, left);
        Py_XDECREF(pairs);
        Py_XDECREF(left);
        goto done;
    }
    for (Py_ssize_t i = 0; i < nf; i++) {
        last[fast[i]] = now;
        due_of(self, fast[i], now, j, budgets[i], 1);
    }
    out = PyTuple_Pack(3, slow, Py_None, Py_None);
done:
    Py_XDECREF(slow);
    PyMem_Free(fast);
    PyMem_Free(budgets);
    PyBuffer_Release(&kv);
    PyBuffer_Release(&gv);
    return out;
}

/* dues(ks, budgets, now, j): _dues of pairs ks (a list) with budgets (a list, m) from the state
 * `now`: their due times and what is left past the phase written; None if the state is not
 * between two of the phase's samples (nothing written) */
static PyObject *phase_dues(PhaseObject *self, PyObject *args)
{
    PyObject *ks, *budgets;
    double now;
    Py_ssize_t j;
    if (!PyArg_ParseTuple(args, "O!O!dn", &PyList_Type, &ks, &PyList_Type, &budgets, &now, &j))
        return NULL;
    if (j < self->i0 + 1 || j > self->i1)
        Py_RETURN_NONE;
    const Py_ssize_t m = PyList_GET_SIZE(ks);
    if (PyList_GET_SIZE(budgets) != m) {
        PyErr_SetString(PyExc_ValueError, "dues: ks and budgets of different lengths");
        return NULL;
    }
    for (Py_ssize_t pass = 0; pass < 2; pass++) /* all read and checked first: nothing written on an error */
        for (Py_ssize_t i = 0; i < m; i++) {
            const Py_ssize_t k = PyLong_AsSsize_t(PyList_GET_ITEM(ks, i));
            const double budget = PyFloat_AsDouble(PyList_GET_ITEM(budgets, i));
            if (PyErr_Occurred())
                return NULL;
            if (k < 0 || k >= self->pairs) {
                PyErr_SetString(PyExc_ValueError, "dues: a pair out of range");
                return NULL;
            }
            if (pass)
                due_of(self, k, now, j, budget, 1);
        }
    Py_RETURN_TRUE;
}

static PyMethodDef phase_methods[] = {
    {"settle", (PyCFunction)phase_settle, METH_VARARGS,
     "settle(ks, gaps, now, j, batch) -> (to settle, clear pairs for _due_many or None, their budgets or None)"},
    {"dues", (PyCFunction)phase_dues, METH_VARARGS, "dues(ks, budgets, now, j) -> True, or None (nothing done)"},
    {"step", (PyCFunction)phase_step, METH_VARARGS,
     "step(now, j, position, quaternion) -> [(pair, distance, point), ...] to settle, or None (the Python code's state)"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject PhaseType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "olp.sim._sweepkernel.Phase",
    .tp_basicsize = sizeof(PhaseObject),
    .tp_dealloc = (destructor)phase_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "One sweep phase's arrays for its state steps (see the module's text).",
    .tp_methods = phase_methods,
    .tp_init = (initproc)phase_init,
    .tp_new = PyType_GenericNew,
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_sweepkernel",
                                    "The compiled state step of olp.sim.sweep (see the C file's text).", -1, NULL};

PyMODINIT_FUNC PyInit__sweepkernel(void)
{
    if (PyType_Ready(&PhaseType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (!m)
        return NULL;
    Py_INCREF(&PhaseType);
    if (PyModule_AddObject(m, "Phase", (PyObject *)&PhaseType) < 0) {
        Py_DECREF(&PhaseType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
