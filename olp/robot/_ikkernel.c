/* The compiled IK kernel of olp.robot (issue 15): the OPW closed form of ik_opw._solve_one for one
 * pose and for batches (ik_opw.solve_batch), the UR-type closed form of ik_ur.solve for one pose,
 * and the rest of Robot.ik's closed-form path: the duplicates of a wrist singularity dropped
 * (Robot._same_solution), branch labels (for UR-type arms from an FK, see ur_arm_code), every extra
 * turn within the limits (ik_opw.turns_of_each, from the tables of ik_opw.turn_axes) and the stable
 * sort nearest first (robot._nearest_first). Beside IK: the batched walk down the chain of
 * batch.joint_frames (chain_frames: joint origins, axes and flange poses of N joint vectors).
 *
 * The Python code stays the reference (olp.robot.native decides which runs): the same operations
 * in the same order, so the same numbers up to the last bit of a libm call (math.hypot is CPython's
 * own). The batch alone trades libm's atan2 and hypot for fast_atan2 and sqrt(a^2 + b^2), within
 * 2 ulp of them (libm's atan2 was most of its time). Build with -ffp-contract=off: a fused
 * multiply-add would change the last bits against the Python code.
 *
 * No numpy C API: matrices come in and joints go out through the buffer protocol (float64; a
 * single pose's matrix may also be nested sequences); an input the kernel does not take makes the
 * call return None and the caller takes the Python path.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NCONST 36 /* OpwGeometry.scalars */
#define UR_CONST 86 /* ik_ur.native_constants */
#define CHAIN (6 * 16 + 16 + 18 + 3)
#define DOF 6
#define STEP 34 /* batch.joint_frames' steps, per joint: offset 3, axis in the frame before it 3, A0 9, A1 9,
                 A2 9, prismatic 1 */
#define CAPSULE "olp.robot._ikkernel.Kernel"

static const double PI = 3.141592653589793;
static const double TWO_PI = 6.283185307179586;

/* Python's float % (the sign of the divisor), also numpy's remainder. */
static double py_mod(double a, double b)
{
    double mod = fmod(a, b);
    if (mod != 0.0) {
        if ((b < 0.0) != (mod < 0.0))
            mod += b;
    }
    else {
        mod = copysign(0.0, b);
    }
    return mod;
}

static double wrap(double a) { return py_mod(a + PI, TWO_PI) - PI; }

/* -- the turn tables of ik_opw.turn_axes ------------------------------------------------------ */

enum { OPT_EXACT = -1, OPT_NONE = 0, OPT_ONE = 1, OPT_MANY = 2 };

typedef struct {
    int finite;
    double lo, hi, lo_t, hi_t;
    Py_ssize_t ncuts;
    double *cuts;          /* ncuts */
    int *kind;             /* ncuts + 1: OPT_* */
    Py_ssize_t *start;     /* into values */
    Py_ssize_t *count;
    double *values;
} Axis;

typedef struct {
    double c[NCONST];
    int has_axes;
    Axis axis[DOF];
    double flip_sign, flip_offset;
    int arm_bits[8];
    PyObject *labels[8]; /* the Branch of each code */
    int has_ur, has_chain;
    double ur[UR_CONST];   /* UrGeometry.scalar, flattened as ik_ur.native_constants */
    double chain[CHAIN];   /* the chain for the branch labels: 6 fixed 4x4, end 4x4, 6 axes, forward at q = 0 */
} Kernel;

static void kernel_free(Kernel *k)
{
    for (int j = 0; j < DOF; j++) {
        free(k->axis[j].cuts);
        free(k->axis[j].kind);
        free(k->axis[j].start);
        free(k->axis[j].count);
        free(k->axis[j].values);
    }
    for (int i = 0; i < 8; i++)
        Py_XDECREF(k->labels[i]);
    free(k);
}

static void capsule_free(PyObject *capsule)
{
    Kernel *k = (Kernel *)PyCapsule_GetPointer(capsule, CAPSULE);
    if (k != NULL)
        kernel_free(k);
}

static int read_doubles(PyObject *seq, double *out, Py_ssize_t n, const char *what)
{
    PyObject *fast = PySequence_Fast(seq, what);
    if (fast == NULL)
        return -1;
    if (PySequence_Fast_GET_SIZE(fast) != n) {
        Py_DECREF(fast);
        PyErr_Format(PyExc_ValueError, "%s: expected %zd numbers", what, n);
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        out[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(fast, i));
        if (out[i] == -1.0 && PyErr_Occurred()) {
            Py_DECREF(fast);
            return -1;
        }
    }
    Py_DECREF(fast);
    return 0;
}

/* One axis of turn_axes: None (continuous) or (cuts, offsets, lo, hi, lo_t, hi_t); an offset is
 * None (the exact rule decides), a float (the one turn) or a tuple of floats (none or several). */
static int read_axis(PyObject *spec, Axis *axis)
{
    if (spec == Py_None) {
        axis->finite = 0;
        return 0;
    }
    if (!PyTuple_Check(spec) || PyTuple_GET_SIZE(spec) != 6) {
        PyErr_SetString(PyExc_ValueError, "a turn axis is None or (cuts, offsets, lo, hi, lo_t, hi_t)");
        return -1;
    }
    axis->finite = 1;
    double limits[4];
    for (int i = 0; i < 4; i++) {
        limits[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(spec, 2 + i));
        if (limits[i] == -1.0 && PyErr_Occurred())
            return -1;
    }
    axis->lo = limits[0], axis->hi = limits[1], axis->lo_t = limits[2], axis->hi_t = limits[3];
    PyObject *cuts = PySequence_Fast(PyTuple_GET_ITEM(spec, 0), "cuts");
    if (cuts == NULL)
        return -1;
    PyObject *offsets = PySequence_Fast(PyTuple_GET_ITEM(spec, 1), "offsets");
    if (offsets == NULL) {
        Py_DECREF(cuts);
        return -1;
    }
    Py_ssize_t n = PySequence_Fast_GET_SIZE(cuts), total = 0;
    int status = -1;
    if (PySequence_Fast_GET_SIZE(offsets) != n + 1) {
        PyErr_SetString(PyExc_ValueError, "a turn table has one offset more than cuts");
        goto done;
    }
    for (Py_ssize_t i = 0; i <= n; i++) {
        PyObject *o = PySequence_Fast_GET_ITEM(offsets, i);
        if (PyTuple_Check(o))
            total += PyTuple_GET_SIZE(o);
        else if (o != Py_None)
            total += 1;
    }
    axis->ncuts = n;
    axis->cuts = malloc(sizeof(double) * (n + 1));
    axis->kind = malloc(sizeof(int) * (n + 1));
    axis->start = malloc(sizeof(Py_ssize_t) * (n + 1));
    axis->count = malloc(sizeof(Py_ssize_t) * (n + 1));
    axis->values = malloc(sizeof(double) * (total + 1));
    if (!axis->cuts || !axis->kind || !axis->start || !axis->count || !axis->values) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        axis->cuts[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(cuts, i));
        if (axis->cuts[i] == -1.0 && PyErr_Occurred())
            goto done;
    }
    Py_ssize_t at = 0;
    for (Py_ssize_t i = 0; i <= n; i++) {
        PyObject *o = PySequence_Fast_GET_ITEM(offsets, i);
        axis->start[i] = at;
        if (o == Py_None) {
            axis->kind[i] = OPT_EXACT;
            axis->count[i] = 0;
        }
        else if (PyTuple_Check(o)) {
            Py_ssize_t m = PyTuple_GET_SIZE(o);
            axis->kind[i] = m == 0 ? OPT_NONE : OPT_MANY;
            axis->count[i] = m;
            for (Py_ssize_t j = 0; j < m; j++) {
                axis->values[at] = PyFloat_AsDouble(PyTuple_GET_ITEM(o, j));
                if (axis->values[at++] == -1.0 && PyErr_Occurred())
                    goto done;
            }
        }
        else {
            axis->kind[i] = OPT_ONE;
            axis->count[i] = 1;
            axis->values[at] = PyFloat_AsDouble(o);
            if (axis->values[at++] == -1.0 && PyErr_Occurred())
                goto done;
        }
    }
    status = 0;
done:
    Py_DECREF(cuts);
    Py_DECREF(offsets);
    return status;
}

/* kernel(constants, axes=None, flip_sign=1.0, flip_offset=0.0, arm_bits=None, labels=None) */
static PyObject *make_kernel(PyObject *self, PyObject *args, PyObject *kwargs)
{
    static char *names[] = {"constants", "axes", "flip_sign", "flip_offset", "arm_bits", "labels", "ur", "chain",
                            NULL};
    PyObject *constants, *axes = Py_None, *arm_bits = Py_None, *labels = Py_None, *ur = Py_None,
             *chain = Py_None;
    double flip_sign = 1.0, flip_offset = 0.0;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "O|OddOOOO", names, &constants, &axes, &flip_sign,
                                     &flip_offset, &arm_bits, &labels, &ur, &chain))
        return NULL;
    Kernel *k = calloc(1, sizeof(Kernel));
    if (k == NULL)
        return PyErr_NoMemory();
    k->flip_sign = flip_sign, k->flip_offset = flip_offset;
    if (constants == Py_None) {
        for (int i = 0; i < NCONST; i++)
            k->c[i] = NAN;
    }
    else if (read_doubles(constants, k->c, NCONST, "constants") < 0)
        goto fail;
    if (axes != Py_None) {
        PyObject *fast = PySequence_Fast(axes, "axes");
        if (fast == NULL)
            goto fail;
        if (PySequence_Fast_GET_SIZE(fast) != DOF) {
            Py_DECREF(fast);
            PyErr_SetString(PyExc_ValueError, "axes: six turn axes expected");
            goto fail;
        }
        for (int j = 0; j < DOF; j++) {
            if (read_axis(PySequence_Fast_GET_ITEM(fast, j), &k->axis[j]) < 0) {
                Py_DECREF(fast);
                goto fail;
            }
        }
        Py_DECREF(fast);
        k->has_axes = 1;
    }
    if (arm_bits != Py_None) {
        double bits[8];
        if (read_doubles(arm_bits, bits, 8, "arm_bits") < 0)
            goto fail;
        for (int i = 0; i < 8; i++)
            k->arm_bits[i] = (int)bits[i];
    }
    if (labels != Py_None) {
        PyObject *fast = PySequence_Fast(labels, "labels");
        if (fast == NULL)
            goto fail;
        if (PySequence_Fast_GET_SIZE(fast) != 8) {
            Py_DECREF(fast);
            PyErr_SetString(PyExc_ValueError, "labels: the 8 branches by code expected");
            goto fail;
        }
        for (int i = 0; i < 8; i++) {
            k->labels[i] = PySequence_Fast_GET_ITEM(fast, i);
            Py_INCREF(k->labels[i]);
        }
        Py_DECREF(fast);
    }
    if (ur != Py_None) {
        if (read_doubles(ur, k->ur, UR_CONST, "ur") < 0)
            goto fail;
        k->has_ur = 1;
    }
    if (chain != Py_None) {
        if (read_doubles(chain, k->chain, CHAIN, "chain") < 0)
            goto fail;
        k->has_chain = 1;
    }
    PyObject *capsule = PyCapsule_New(k, CAPSULE, capsule_free);
    if (capsule == NULL)
        goto fail;
    return capsule;
fail:
    kernel_free(k);
    return NULL;
}

static Kernel *get_kernel(PyObject *capsule)
{
    return (Kernel *)PyCapsule_GetPointer(capsule, CAPSULE);
}

/* -- atan2 for the batch ------------------------------------------------------------------------- */

/* atan(k / 32), k = 0..32, correctly rounded (checked against a 60-digit series) */
static const double ATAN_32THS[33] = {
    0.0, 0.031239833430268277, 0.06241880999595735, 0.09347678115858947,
    0.12435499454676144, 0.15499674192394097, 0.18534794999569476, 0.21535769969773805,
    0.24497866312686414, 0.2741674511196588, 0.3028848683749714, 0.3310960767041321,
    0.35877067027057225, 0.38588266939807375, 0.4124104415973873, 0.43833655985795783,
    0.4636476090008061, 0.48833395105640554, 0.5123894603107377, 0.5358112379604637,
    0.5585993153435624, 0.5807563535676704, 0.6022873461349642, 0.6231993299340659,
    0.6435011087932844, 0.6632029927060933, 0.6823165548747481, 0.7008544078844502,
    0.7188299996216245, 0.7362574289814281, 0.7531512809621944, 0.7695264804056583,
    0.7853981633974483};

/* atan(t) for t in [0, 1]: atan(k/32) + atan(u), u = (t - k/32) / (1 + t k/32) with |u| <= 1/64,
 * whose Taylor series to u^9 leaves less than 1e-18 relative. t - k/32 is exact (Sterbenz). */
static inline double atan_unit(double t)
{
    /* k = round(32 t) without a float-int conversion on the way: adding 1.5 * 2^52 rounds to an
     * integer, whose low mantissa bits are k (0..32) */
    const double round = 6755399441055744.0, shifted = t * 32.0 + round;
    long long bits;
    memcpy(&bits, &shifted, sizeof bits);
    const int k = (int)(bits & 63);
    const double tk = 0.03125 * (shifted - round);
    const double u = (t - tk) / (1.0 + t * tk), u2 = u * u;
    const double p = u2 * (-1.0 / 3.0 + u2 * (1.0 / 5.0 + u2 * (-1.0 / 7.0 + u2 * (1.0 / 9.0))));
    return ATAN_32THS[k] + (u + u * p);
}

/* atan2 within about 1 ulp of libm's (tests/robot/test_native.py measures it), about three times
 * as fast: libm's atan2 was most of the batch's time (18 a pose). Zeros, infinities and NaN go to
 * libm. The batch only: the single-pose path keeps libm's, as math.atan2. */
static inline double fast_atan2(double y, double x)
{
    /* without branches on the data (their mispredictions cost more than the arithmetic): the octant
     * by table, atan2 = (offset + sign * atan(t)) + the offset's low part, exact for offset 0 */
    static const double OFFSET[4] = {0.0, 1.5707963267948966, 3.141592653589793, 1.5707963267948966};
    static const double OFFSET_LO[4] = {0.0, 6.123233995736766e-17, 1.2246467991473532e-16,
                                        6.123233995736766e-17};
    static const double SIGN[4] = {1.0, -1.0, -1.0, 1.0};
    const double ax = fabs(x), ay = fabs(y);
    if (!(ax > 0.0 && ay > 0.0 && ax < INFINITY && ay < INFINITY))
        return atan2(y, x);
    const int steep = ay > ax, octant = steep + 2 * (x < 0.0);
    /* x < 0: pi - atan(t) (flat) or pi/2 + atan(t) (steep, pi - (pi/2 - atan(t))) */
    const double t = (ax < ay ? ax : ay) / (ay < ax ? ax : ay); /* min / max: minsd, maxsd */
    const double a = (OFFSET[octant] + SIGN[octant] * atan_unit(t)) + OFFSET_LO[octant];
    return copysign(a, y);
}

/* The C-contiguous buffers of n objects, the last `writable` of them writable; on failure none is
 * held and -1 returned (the error set). */
static int get_buffers(PyObject **objs, Py_buffer *views, int n, int writable)
{
    for (int i = 0; i < n; i++) {
        int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (i >= n - writable ? PyBUF_WRITABLE : 0);
        if (PyObject_GetBuffer(objs[i], &views[i], flags) < 0) {
            while (i-- > 0)
                PyBuffer_Release(&views[i]);
            return -1;
        }
    }
    return 0;
}

static void release_buffers(Py_buffer *views, int n);

/* the C-contiguous buffers of a call's n positional arguments, the last `writable` writable; -1 (the
 * error set) when there are not n or a buffer is not to be had */
static int call_buffers(PyObject *args, Py_buffer *views, int n, int writable, const char *name)
{
    if (PyTuple_GET_SIZE(args) != n) {
        PyErr_Format(PyExc_TypeError, "%s takes %d arguments", name, n);
        return -1;
    }
    return get_buffers(PySequence_Fast_ITEMS(args), views, n, writable);
}

/* call_buffers, all of them float64 */
static int float_buffers(PyObject *args, Py_buffer *views, int n, int writable, const char *name)
{
    if (call_buffers(args, views, n, writable, name) < 0)
        return -1;
    for (int i = 0; i < n; i++) {
        if (strcmp(views[i].format, "d")) {
            PyErr_Format(PyExc_ValueError, "%s: float64 arrays expected", name);
            release_buffers(views, n);
            return -1;
        }
    }
    return 0;
}

/* the buffers of a call's n arguments, all float64 arrays, the last `writable` writable; the
 * number of joints of the first (batch._Prepared.packed: STEP values per joint and 12) */
static Py_ssize_t argument_buffers(PyObject *args, Py_buffer *views, int n, int writable, const char *name)
{
    if (float_buffers(args, views, n, writable, name) < 0)
        return -1;
    Py_ssize_t dof = (views[0].len / (Py_ssize_t)sizeof(double) - 12) / STEP;
    if (dof < 1 || views[0].len != (dof * STEP + 12) * (Py_ssize_t)sizeof(double)) {
        PyErr_Format(PyExc_ValueError, "%s: the chain's steps (batch._Prepared.packed) expected first", name);
        release_buffers(views, n);
        return -1;
    }
    return dof;
}

static void release_buffers(Py_buffer *views, int n)
{
    for (int i = 0; i < n; i++)
        PyBuffer_Release(&views[i]);
}

/* the batch's atan2 over arrays, for the tests: atan2_batch(y, x, out) */
static PyObject *atan2_batch(PyObject *self, PyObject *args)
{
    PyObject *objs[3];
    if (!PyArg_ParseTuple(args, "OOO", &objs[0], &objs[1], &objs[2]))
        return NULL;
    Py_buffer views[3];
    if (get_buffers(objs, views, 3, 1) < 0)
        return NULL;
    Py_buffer y = views[0], x = views[1], out = views[2];
    PyObject *result = NULL;
    if (strcmp(y.format, "d") || strcmp(x.format, "d") || strcmp(out.format, "d") || y.len != x.len ||
        y.len != out.len) {
        PyErr_SetString(PyExc_ValueError, "atan2_batch: three float64 arrays of one length expected");
    }
    else {
        const double *py = y.buf, *px = x.buf;
        double *po = out.buf;
        for (Py_ssize_t i = 0; i < y.len / (Py_ssize_t)sizeof(double); i++)
            po[i] = fast_atan2(py[i], px[i]);
        result = Py_None;
        Py_INCREF(result);
    }
    release_buffers(views, 3);
    return result;
}

/* -- the closed form ---------------------------------------------------------------------------- */

/* ik_opw._solve_one: the reachable branches of one pose. m: the 4x4's first three rows (12 numbers);
 * hint wrapped to (-pi, pi]. Writes the branch indices and joints, returns their number (<= 8).
 * batch: as _solve_block, the flipped wrist with pi * sign(a) (0 for a = 0) instead of copysign(pi, a);
 * and fast_atan2 and sqrt(a^2 + b^2) for libm's atan2 and hypot (within an ulp or two of them). */
static inline int opw_solve_one(const double *c, const double *m, double hint, const int batch, int *index_out,
                                double (*q_out)[DOF])
{
#define ATAN2(y, x) (batch ? fast_atan2((y), (x)) : atan2((y), (x)))
    const double w0 = c[0], w1 = c[1], w2 = c[2], b = c[3];
    const double p00 = c[4], p01 = c[5], p02 = c[6], p10 = c[7], p11 = c[8], p12 = c[9], p20 = c[10],
                 p21 = c[11], p22 = c[12];
    const double g00 = c[13], g01 = c[14], g02 = c[15], g10 = c[16], g11 = c[17], g12 = c[18], g20 = c[19],
                 g21 = c[20], g22 = c[21];
    const double l2sq = c[22], l3sq = c[23], l2l3x2 = c[24], sx = c[25], sz = c[26], ux = c[27], uz = c[28],
                 fx = c[29], fz = c[30], beta_diff = c[31], s1 = c[32], s2 = c[33], s3 = c[34], sigma = c[35];
    (void)p01, (void)p11, (void)p21;
    const double r00 = m[0], r01 = m[1], r02 = m[2], x = m[3];
    const double r10 = m[4], r11 = m[5], r12 = m[6], y = m[7];
    const double r20 = m[8], r21 = m[9], r22 = m[10], z = m[11];
    const double cx = x + r00 * w0 + r01 * w1 + r02 * w2;
    const double cy = y + r10 * w0 + r11 * w1 + r12 * w2;
    const double cz = z + r20 * w0 + r21 * w1 + r22 * w2;
    const double rho2 = cx * cx + cy * cy;
    int n = 0;
    if (!(rho2 >= b * b - 1e-15))
        return 0;
    double radius = rho2 - b * b;
    radius = sqrt(radius > 0.0 ? radius : 0.0);
    const double inv_rho2 = 1.0 / (rho2 > 1e-300 ? rho2 : 1e-300);
    const double h00 = r00 * p00 + r01 * p10 + r02 * p20;
    const double h10 = r10 * p00 + r11 * p10 + r12 * p20;
    const double h20 = r20 * p00 + r21 * p10 + r22 * p20;
    const double h02 = r00 * p02 + r01 * p12 + r02 * p22;
    const double h12 = r10 * p02 + r11 * p12 + r12 * p22;
    const double h22 = r20 * p02 + r21 * p12 + r22 * p22;
    int have_hint = 0;
    double hint_c = 0.0, hint_s = 0.0;
    int index = -2;
    for (int si = 0; si < 2; si++) {
        const double r = (si == 0 ? 1.0 : -1.0) * radius;
        const double cphi = (cx * r + cy * b) * inv_rho2, sphi = (cy * r - cx * b) * inv_rho2;
        const double px = r - sx, pz = cz - sz;
        const double p2 = px * px + pz * pz;
        const double cos_elbow = (p2 - l2sq - l3sq) / l2l3x2;
        if (!(fabs(cos_elbow) <= 1.0 + 1e-12)) {
            index += 4;
            continue;
        }
        const double q1 = s1 * ATAN2(sphi, cphi);
        const double elbow = acos(cos_elbow < -1.0 ? -1.0 : cos_elbow > 1.0 ? 1.0 : cos_elbow);
        const double inv_p2 = 1.0 / (p2 > 1e-300 ? p2 : 1e-300);
        const double k00 = cphi * h00 + sphi * h10, k10 = -sphi * h00 + cphi * h10, k20 = h20;
        const double k02 = cphi * h02 + sphi * h12, k12 = -sphi * h02 + cphi * h12, k22 = h22;
        for (int ei = 0; ei < 2; ei++) {
            index += 2;
            const double v = py_mod((ei == 0 ? -1.0 : 1.0) * elbow - beta_diff + PI, TWO_PI) - PI;
            const double cv = cos(v), sv = sin(v);
            const double ex = ux + cv * fx - sv * fz, ez = uz + sv * fx + cv * fz;
            const double cu = (px * ex + pz * ez) * inv_p2, su = (pz * ex - px * ez) * inv_p2;
            const double q2 = -s2 * ATAN2(su, cu), q3 = -s3 * v;
            const double ct = cu * cv - su * sv, st = su * cv + cu * sv;
            const double m00 = ct * k00 + st * k20, m10 = k10, m20 = -st * k00 + ct * k20;
            const double m02 = ct * k02 + st * k22, m12 = k12, m22 = -st * k02 + ct * k22;
            const double w00 = g00 * m00 + g01 * m10 + g02 * m20;
            const double w10 = g10 * m00 + g11 * m10 + g12 * m20;
            const double w20 = g20 * m00 + g21 * m10 + g22 * m20;
            const double w02 = g00 * m02 + g01 * m12 + g02 * m22;
            const double w12 = g10 * m02 + g11 * m12 + g12 * m22;
            const double w22 = g20 * m02 + g21 * m12 + g22 * m22;
            const double sin5 = batch ? sqrt(w02 * w02 + w12 * w12) : hypot(w02, w12);
            const double q5 = ATAN2(sin5, w22);
            double c4, s4, q4;
            const int singular = sin5 < 1e-12;
            if (singular) { /* wrist singular: q4 keeps the hint */
                if (!have_hint) {
                    hint_c = cos(hint), hint_s = sin(hint), have_hint = 1;
                }
                c4 = hint_c, s4 = hint_s, q4 = hint;
            }
            else {
                const double inv5 = 1.0 / sin5;
                c4 = w02 * inv5, s4 = w12 * inv5, q4 = ATAN2(w12, w02);
            }
            const double q6 = sigma * ATAN2(-s4 * w00 + c4 * w10, w22 * (c4 * w00 + s4 * w10) - sin5 * w20);
            double *row = q_out[n];
            index_out[n++] = index;
            row[0] = q1, row[1] = q2, row[2] = q3, row[3] = q4, row[4] = q5, row[5] = q6;
            double *flip = q_out[n];
            index_out[n++] = index + 1;
            flip[0] = q1, flip[1] = q2, flip[2] = q3, flip[4] = -q5;
            if (singular) {
                flip[3] = hint, flip[5] = q6;
            }
            else if (batch) {
                const double a4 = q4 + 1e-300, a6 = q6 + 1e-300;
                flip[3] = q4 - PI * (a4 > 0.0 ? 1.0 : a4 < 0.0 ? -1.0 : a4);
                flip[5] = q6 - PI * (a6 > 0.0 ? 1.0 : a6 < 0.0 ? -1.0 : a6);
            }
            else {
                flip[3] = q4 - copysign(PI, q4 + 1e-300);
                flip[5] = q6 - copysign(PI, q6 + 1e-300);
            }
        }
    }
    return n;
#undef ATAN2
}

/* matrix[i][j] for the first three rows and four columns, as the Python code reads a matrix that is
 * not a float64 array; 0 where that fails (no error set: the Python code then says what is wrong). */
static int read_nested(PyObject *obj, double *m)
{
    for (Py_ssize_t i = 0; i < 3; i++) {
        PyObject *row = PySequence_GetItem(obj, i);
        if (row == NULL)
            goto fail;
        for (Py_ssize_t j = 0; j < 4; j++) {
            PyObject *x = PySequence_GetItem(row, j);
            if (x == NULL || PyUnicode_Check(x) || PyBytes_Check(x) || PyByteArray_Check(x)) {
                Py_XDECREF(x);
                Py_DECREF(row);
                goto fail;
            }
            m[4 * i + j] = PyFloat_AsDouble(x);
            Py_DECREF(x);
            if (m[4 * i + j] == -1.0 && PyErr_Occurred()) {
                Py_DECREF(row);
                goto fail;
            }
        }
        Py_DECREF(row);
    }
    return 1;
fail:
    PyErr_Clear();
    return 0;
}

/* The first three rows of a 4x4 (or 3x4) matrix: a float64 C-contiguous buffer, else read as nested
 * sequences; 0 if neither works (no error set: the caller takes the Python path). */
/* A float64 element of a strided buffer */
static double element(const Py_buffer *view, Py_ssize_t i, Py_ssize_t j)
{
    double x;
    const char *at = (const char *)view->buf + i * view->strides[0] + (view->ndim > 1 ? j * view->strides[1] : 0);
    memcpy(&x, at, sizeof x);
    return x;
}

static int read_matrix(PyObject *obj, double *m)
{
    Py_buffer view;
    if (PyObject_GetBuffer(obj, &view, PyBUF_RECORDS_RO) < 0) {
        PyErr_Clear();
        return read_nested(obj, m);
    }
    int ok = view.format != NULL && strcmp(view.format, "d") == 0 && view.ndim == 2 && view.shape[0] >= 3 &&
             view.shape[1] == 4;
    for (Py_ssize_t i = 0; ok && i < 3; i++) {
        for (Py_ssize_t j = 0; j < 4; j++)
            m[4 * i + j] = element(&view, i, j);
    }
    PyBuffer_Release(&view);
    return ok ? 1 : read_nested(obj, m);
}

/* A float64 vector of n (any strides); 0 if obj is not one (no error set). */
static int read_vector(PyObject *obj, double *v, Py_ssize_t n)
{
    Py_buffer view;
    if (PyObject_GetBuffer(obj, &view, PyBUF_RECORDS_RO) < 0) {
        PyErr_Clear();
        return 0;
    }
    int ok = view.format != NULL && strcmp(view.format, "d") == 0 && view.ndim == 1 && view.shape[0] == n;
    for (Py_ssize_t i = 0; ok && i < n; i++)
        v[i] = element(&view, i, 0);
    PyBuffer_Release(&view);
    return ok;
}

static PyObject *joints_tuple(const double *q)
{
    PyObject *t = PyTuple_New(DOF);
    if (t == NULL)
        return NULL;
    for (int j = 0; j < DOF; j++) {
        PyObject *x = PyFloat_FromDouble(q[j]);
        if (x == NULL) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, j, x);
    }
    return t;
}

static int ur_arm_code(const double *chain, const double *q);

/* [(branch index, q)]; with a chain (ur_base) [(q, shoulder and elbow bits or -1)] */
static PyObject *solutions_list(int n, const int *index, double (*q)[DOF], const double *chain)
{
    PyObject *out = PyList_New(n);
    if (out == NULL)
        return NULL;
    for (int i = 0; i < n; i++) {
        PyObject *t = joints_tuple(q[i]);
        PyObject *item = t == NULL ? NULL
                         : chain == NULL ? Py_BuildValue("(iN)", index[i], t)
                                         : Py_BuildValue("(Ni)", t, ur_arm_code(chain, q[i]));
        if (item == NULL) {
            Py_DECREF(out);
            return NULL;
        }
        PyList_SET_ITEM(out, i, item);
    }
    return out;
}

static int ur_solve_one(const double *c, const double *m, double q6_hint, int *index_out, double (*q_out)[DOF]);

/* opw_solve_batch (ur = 0) and ur_solve_batch (ur = 1): (kernel, matrices, hints, out, ok):
 * matrices (N, 4, 4), hints (N,) (OPW: wrapped), out (N, 8, 6) float64 and ok (N, 8) bool
 * written; unreachable branches NaN and False. */
static PyObject *batch_call(PyObject *args, int ur)
{
    PyObject *capsule, *objs[4];
    if (!PyArg_ParseTuple(args, "OOOOO", &capsule, &objs[0], &objs[1], &objs[2], &objs[3]))
        return NULL;
    Kernel *k = get_kernel(capsule);
    if (k == NULL)
        return NULL;
    if (ur && !k->has_ur) {
        PyErr_SetString(PyExc_ValueError, "the kernel has no UR constants");
        return NULL;
    }
    Py_buffer views[4];
    if (get_buffers(objs, views, 4, 2) < 0)
        return NULL;
    Py_buffer mats = views[0], hints = views[1], out = views[2], ok = views[3];
    Py_ssize_t n = mats.len / (Py_ssize_t)(16 * sizeof(double));
    PyObject *result = NULL;
    if (strcmp(mats.format, "d") || strcmp(hints.format, "d") || strcmp(out.format, "d") ||
        mats.len != n * 16 * (Py_ssize_t)sizeof(double) || hints.len != n * (Py_ssize_t)sizeof(double) ||
        out.len != n * 48 * (Py_ssize_t)sizeof(double) || ok.len != n * 8 || ok.itemsize != 1) {
        PyErr_SetString(PyExc_ValueError, "solve_batch: float64 (N,4,4), (N,), (N,8,6) and bool (N,8) expected");
        goto done;
    }
    const double *m = mats.buf, *h = hints.buf;
    double *q = out.buf;
    unsigned char *valid = ok.buf;
    Py_BEGIN_ALLOW_THREADS
    double sol[8][DOF];
    int index[8];
    for (Py_ssize_t i = 0; i < n; i++) {
        int found = ur ? ur_solve_one(k->ur, m + 16 * i, h[i], index, sol)
                       : opw_solve_one(k->c, m + 16 * i, h[i], 1, index, sol);
        double *dest = q + 48 * i;
        unsigned char *flags = valid + 8 * i;
        for (int b = 0; b < 48; b++)
            dest[b] = NAN;
        memset(flags, 0, 8);
        for (int s = 0; s < found; s++) {
            memcpy(dest + DOF * index[s], sol[s], sizeof(sol[s]));
            flags[index[s]] = 1;
        }
    }
    Py_END_ALLOW_THREADS
    result = Py_None;
    Py_INCREF(result);
done:
    release_buffers(views, 4);
    return result;
}

static PyObject *opw_solve_batch(PyObject *self, PyObject *args) { return batch_call(args, 0); }

/* within_turns(q, lower, upper, ok): Robot.ik_batch's limit test on the batch's answer q (N, 8, dof):
 * ok (N, 8) stays set where every axis is within its limits as it is or a whole turn up or down
 * (or its range spans a turn), the same comparisons as numpy's there (a NaN fails them) */
static PyObject *within_turns(PyObject *self, PyObject *args)
{
    PyObject *objs[4];
    if (!PyArg_ParseTuple(args, "OOOO", &objs[0], &objs[1], &objs[2], &objs[3]))
        return NULL;
    Py_buffer views[4];
    if (get_buffers(objs, views, 4, 1) < 0)
        return NULL;
    PyObject *result = NULL;
    Py_ssize_t dof = views[1].len / (Py_ssize_t)sizeof(double);
    Py_ssize_t rows = views[3].len;
    if (strcmp(views[0].format, "d") || strcmp(views[1].format, "d") || strcmp(views[2].format, "d") ||
        views[3].itemsize != 1 || dof < 1 || dof > 16 || views[2].len != views[1].len ||
        views[0].len != rows * dof * (Py_ssize_t)sizeof(double)) {
        PyErr_SetString(PyExc_ValueError, "within_turns: float64 (N,8,dof), (dof,) twice and bool (N,8) expected");
        goto done;
    }
    const double *q = views[0].buf, *lower = views[1].buf, *upper = views[2].buf;
    unsigned char *ok = views[3].buf;
    int spans[16];
    for (Py_ssize_t j = 0; j < dof; j++)
        spans[j] = upper[j] - lower[j] >= 2 * PI;
    for (Py_ssize_t r = 0; r < rows; r++) {
        if (!ok[r])
            continue;
        const double *row = q + r * dof;
        for (Py_ssize_t j = 0; j < dof; j++) {
            const double v = row[j], up = v + 2 * PI, down = v - 2 * PI;
            if (!(spans[j] || (v >= lower[j] && v <= upper[j]) || (up >= lower[j] && up <= upper[j]) ||
                  (down >= lower[j] && down <= upper[j]))) {
                ok[r] = 0;
                break;
            }
        }
    }
    result = Py_None;
    Py_INCREF(result);
done:
    release_buffers(views, 4);
    return result;
}

/* -- the UR closed form (ik_ur.solve) -------------------------------------------------------------- */

static double dot3(const double *u, const double *v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

static void add3(const double *u, const double *v, double *out)
{
    out[0] = u[0] + v[0], out[1] = u[1] + v[1], out[2] = u[2] + v[2];
}

static void sub3(const double *u, const double *v, double *out)
{
    out[0] = u[0] - v[0], out[1] = u[1] - v[1], out[2] = u[2] - v[2];
}

static void cross3(const double *u, const double *v, double *out)
{
    const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
    out[0] = x, out[1] = y, out[2] = z;
}

/* m v (m: 9 numbers by rows) */
static void mv3(const double *m, const double *v, double *out)
{
    const double x = m[0] * v[0] + m[1] * v[1] + m[2] * v[2], y = m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
                 z = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
    out[0] = x, out[1] = y, out[2] = z;
}

/* m^T v */
static void mtv3(const double *m, const double *v, double *out)
{
    const double x = m[0] * v[0] + m[3] * v[1] + m[6] * v[2], y = m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
                 z = m[2] * v[0] + m[5] * v[1] + m[8] * v[2];
    out[0] = x, out[1] = y, out[2] = z;
}

/* ik_ur._turn: Rodrigues with the angle's cosine and sine given */
static void turn3(const double *k, double c, double s, const double *v, double *out)
{
    double cr[3];
    const double kv = dot3(k, v) * (1.0 - c);
    cross3(k, v, cr);
    const double x = v[0] * c + cr[0] * s + k[0] * kv, y = v[1] * c + cr[1] * s + k[1] * kv,
                 z = v[2] * c + cr[2] * s + k[2] * kv;
    out[0] = x, out[1] = y, out[2] = z;
}

/* ik_ur._angle */
static double angle3(const double *k, const double *u, const double *v)
{
    double cr[3];
    cross3(u, v, cr);
    return atan2(dot3(k, cr), dot3(u, v) - dot3(u, k) * dot3(v, k));
}

static double py_clip1(double x)
{
    const double m = x < 1.0 ? x : 1.0; /* min(1.0, x) */
    return m > -1.0 ? m : -1.0;         /* max(-1.0, ...) */
}

/* wrap(a), without fmod where a + pi already lies in (0, 2 pi): fmod of a value within its divisor
 * is that value (exactly), so the answer is the same number; the UR closed form's angles mostly do */
static double wrap_quick(double a)
{
    const double x = a + PI;
    return x > 0.0 && x < TWO_PI ? x - PI : wrap(a);
}

/* ik_ur.solve for one pose (m: the 4x4's first three rows), the same operations in the same order */
static int ur_solve_one(const double *c, const double *m, double q6_hint, int *index_out, double (*q_out)[DOF])
{
    const double *o = c, *a = c + 18, *y = c + 36, *x1 = c + 39, *w_f = c + 42, *a6_f = c + 45;
    const double phase5 = c[48], *m0 = c + 49, *m0_inv = c + 58, *m0_inv_t = c + 67, *o45 = c + 70;
    const double l2 = c[73], l3 = c[74], gamma0 = c[75], *upper = c + 76, *fore = c + 79, *signs = c + 82;
    const double offset = c[85];
    const double rot[9] = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]}, pos[3] = {m[3], m[7], m[11]};
    double r[3];
    mv3(rot, w_f, r);
    add3(r, pos, r);
    sub3(r, o, r);
    const double ca = dot3(r, y), sa = dot3(r, x1);
    const double rho = hypot(ca, sa);
    if (rho == 0.0 || fabs(offset / rho) > 1.0 + 1e-12)
        return 0;
    const double spread1 = acos(py_clip1(offset / rho));
    double axis6[3];
    mv3(rot, a6_f, axis6);
    int n = 0;
    for (int k1 = 0; k1 < 2; k1++) {
        const double q1 = k1 == 0 ? atan2(sa, ca) + spread1 : atan2(sa, ca) - spread1;
        const double c1 = cos(q1), s1 = sin(q1);
        double y1[3], cr[3], v[3], tmp[3];
        turn3(a, c1, s1, y, y1);
        cross3(axis6, y1, cr);
        const double spread5 = atan2(sqrt(dot3(cr, cr)), dot3(axis6, y1));
        mtv3(rot, y1, tmp);
        mv3(m0, tmp, v);
        for (int k5 = 0; k5 < 2; k5++) {
            const double q5 = k5 == 0 ? phase5 + spread5 : phase5 - spread5;
            const double c5 = cos(q5), s5 = sin(q5);
            double u[3], t[3], p[3], reach[3];
            turn3(a + 12, c5, -s5, y, u);
            const double q6 = fabs(sin(spread5)) < 1e-9 ? wrap(q6_hint) : angle3(a + 15, v, u);
            const double c6 = cos(q6), s6 = sin(q6);
            turn3(a + 12, c5, -s5, x1, tmp);
            turn3(a + 15, c6, -s6, tmp, t);
            mtv3(m0, t, tmp);
            mv3(rot, tmp, tmp);
            turn3(a, c1, -s1, tmp, t);
            const double phi = angle3(y, x1, t);
            turn3(a + 12, c5, -s5, o45, tmp);
            add3(o + 12, tmp, p);
            sub3(p, o + 15, tmp);
            turn3(a + 15, c6, -s6, tmp, p);
            add3(o + 15, p, p);
            mv3(m0_inv, p, tmp);
            add3(tmp, m0_inv_t, tmp);
            mv3(rot, tmp, p);
            add3(p, pos, p);
            sub3(p, o, tmp);
            turn3(a, c1, -s1, tmp, reach);
            add3(reach, o, reach);
            sub3(reach, o + 3, reach);
            const double along = dot3(reach, y);
            for (int i = 0; i < 3; i++)
                reach[i] = reach[i] - along * y[i];
            const double cos3 = (dot3(reach, reach) - pow(l2, 2.0) - pow(l3, 2.0)) / (2.0 * l2 * l3);
            if (fabs(cos3) > 1.0 + 1e-12)
                continue;
            const double spread3 = acos(py_clip1(cos3));
            for (int k3 = 0; k3 < 2; k3++) {
                const double theta3 = k3 == 0 ? spread3 - gamma0 : -spread3 - gamma0;
                double elbow[3];
                turn3(y, cos(theta3), sin(theta3), fore, tmp);
                add3(upper, tmp, elbow);
                const double theta2 = angle3(y, elbow, reach);
                const double q[DOF] = {q1, signs[0] * theta2, signs[1] * theta3,
                                       signs[2] * (phi - theta2 - theta3), q5, q6};
                index_out[n] = (k1 * 2 + k5) * 2 + k3;
                for (int j = 0; j < DOF; j++)
                    q_out[n][j] = wrap_quick(q[j]);
                n++;
            }
        }
    }
    return n;
}

/* 4x4 products by rows: out = a b (out may not be a or b) */
static void mm4(const double *a, const double *b, double *out)
{
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            out[4 * i + j] = a[4 * i] * b[j] + a[4 * i + 1] * b[4 + j] + a[4 * i + 2] * b[8 + j] + a[4 * i + 3] * b[12 + j];
    }
}

/* kinematics.axis_rotation: I + s K + (1 - c) K K for the unit axis k */
static void axis_rotation3(const double *k, double angle, double *r)
{
    const double s = sin(angle), c = cos(angle), x = k[0], y = k[1], z = k[2];
    const double kk[9] = {-(y * y + z * z), x * y, x * z, x * y, -(x * x + z * z), y * z, x * z, y * z, -(x * x + y * y)};
    const double kx[9] = {0.0, -z, y, z, 0.0, -x, -y, x, 0.0};
    for (int i = 0; i < 9; i++)
        r[i] = (i % 4 == 0 ? 1.0 : 0.0) + s * kx[i] + (1.0 - c) * kk[i];
}

/* Robot.branch's shoulder and elbow bits (4 back, 2 down) of a UR joint vector, from an FK in plain
 * C; -1 where a deciding product is within 1e-9 of 0 (a shoulder or elbow singularity), where these
 * numbers and numpy's could disagree on its sign: the caller asks Robot.branch. */
static int ur_arm_code(const double *chain, const double *q)
{
    const double *axes = chain + 6 * 16 + 16, *forward0 = axes + 18;
    double t[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, frames[6][16], next[16];
    for (int j = 0; j < 6; j++) {
        mm4(t, chain + 16 * j, frames[j]);
        double rot[9], motion[16] = {0};
        axis_rotation3(axes + 3 * j, q[j], rot);
        for (int i = 0; i < 3; i++) {
            motion[4 * i] = rot[3 * i], motion[4 * i + 1] = rot[3 * i + 1], motion[4 * i + 2] = rot[3 * i + 2];
        }
        motion[15] = 1.0;
        mm4(frames[j], motion, next);
        memcpy(t, next, sizeof t);
    }
    const double f0rot[9] = {frames[0][0], frames[0][1], frames[0][2], frames[0][4], frames[0][5],
                             frames[0][6], frames[0][8], frames[0][9], frames[0][10]};
    double axis1[3], forward[3], rot[9];
    mv3(f0rot, axes, axis1);
    const double norm = sqrt(dot3(axis1, axis1));
    const double unit[3] = {axis1[0] / norm, axis1[1] / norm, axis1[2] / norm};
    axis_rotation3(unit, q[0], rot);
    mv3(rot, forward0, forward);
    const double origin[3] = {frames[0][3], frames[0][7], frames[0][11]};
    const double centre[3] = {frames[4][3], frames[4][7], frames[4][11]};
    const double shoulder[3] = {frames[1][3], frames[1][7], frames[1][11]};
    const double elbow[3] = {frames[2][3], frames[2][7], frames[2][11]};
    double d[3], e[3], side[3], cr[3];
    sub3(centre, origin, d);
    const double back = dot3(forward, d);
    if (fabs(back) < 1e-9)
        return -1;
    const double sign = back < 0.0 ? -1.0 : 1.0;
    const double facing[3] = {forward[0] * sign, forward[1] * sign, forward[2] * sign};
    cross3(unit, facing, side);
    sub3(centre, shoulder, d);
    sub3(elbow, shoulder, e);
    cross3(d, e, cr);
    const double up = dot3(cr, side);
    if (fabs(up) < 1e-9)
        return -1;
    return 4 * (back < 0.0) + 2 * !(up < 0.0);
}

enum { OPW_SOLVE, UR_SOLVE, UR_BASE };

/* the closed form of one pose: (kernel, matrix, hint); None where the matrix is not one */
static PyObject *solve_call(PyObject *args, int what)
{
    PyObject *capsule, *matrix;
    double hint, m[12], q[8][DOF];
    int index[8];
    if (!PyArg_ParseTuple(args, "OOd", &capsule, &matrix, &hint))
        return NULL;
    Kernel *k = get_kernel(capsule);
    if (k == NULL)
        return NULL;
    if (what != OPW_SOLVE && (!k->has_ur || (what == UR_BASE && !k->has_chain))) {
        PyErr_SetString(PyExc_ValueError, "the kernel has no UR constants or no chain");
        return NULL;
    }
    if (!read_matrix(matrix, m))
        Py_RETURN_NONE;
    if (what == OPW_SOLVE)
        return solutions_list(opw_solve_one(k->c, m, hint, 0, index, q), index, q, NULL);
    return solutions_list(ur_solve_one(k->ur, m, hint, index, q), index, q, what == UR_BASE ? k->chain : NULL);
}

/* opw_solve(kernel, matrix, hint) -> [(branch index, q)] as ik_opw._solve_one */
static PyObject *opw_solve(PyObject *self, PyObject *args) { return solve_call(args, OPW_SOLVE); }

/* ur_solve(kernel, matrix, hint) -> [(branch index, q)] as ik_ur.solve */
static PyObject *ur_solve(PyObject *self, PyObject *args) { return solve_call(args, UR_SOLVE); }

/* ur_solve_batch(kernel, matrices, hints, out, ok): ik_ur.solve_batch into out and ok, pose by pose
 * with ik_ur.solve's operations (within a few ulp of the numpy batch, whose products differ) */
static PyObject *ur_solve_batch(PyObject *self, PyObject *args) { return batch_call(args, 1); }

/* ur_base(kernel, matrix, hint) -> [(q, shoulder and elbow bits or -1)] for each solution of
 * ik_ur.solve (-1: Robot.branch decides) */
static PyObject *ur_base(PyObject *self, PyObject *args) { return solve_call(args, UR_BASE); }

/* -- dedupe, turns, sort -------------------------------------------------------------------------- */

/* round(x, 8) == round(y, 8) as Python decides it: the correctly rounded decimals (printf rounds the
 * exact binary value, half to even, as CPython's dtoa does); -0.0 equals 0.0. */
static int same_rounded(double x, double y)
{
    char a[64], b[64];
    snprintf(a, sizeof a, "%.8f", x);
    snprintf(b, sizeof b, "%.8f", y);
    const char *pa = a, *pb = b;
    if (strcmp(a, "-0.00000000") == 0)
        pa = a + 1;
    if (strcmp(b, "-0.00000000") == 0)
        pb = b + 1;
    return strcmp(pa, pb) == 0;
}

/* Robot._same_solution */
static int same_solution(const double *a, const double *b)
{
    for (int j = 0; j < DOF; j++) {
        if (fabs(a[j] - b[j]) > 2e-8)
            return 0;
    }
    for (int j = 0; j < DOF; j++) {
        if (!same_rounded(a[j], b[j]))
            return 0;
    }
    return 1;
}

typedef struct {
    double *q;     /* n * DOF */
    int *code;
    Py_ssize_t n, cap;
} Rows;

static int rows_add(Rows *rows, const double *q, int code)
{
    if (rows->n == rows->cap) {
        Py_ssize_t cap = rows->cap ? 2 * rows->cap : 64;
        double *nq = realloc(rows->q, sizeof(double) * DOF * cap);
        if (nq == NULL)
            return -1;
        rows->q = nq;
        int *nc = realloc(rows->code, sizeof(int) * cap);
        if (nc == NULL)
            return -1;
        rows->code = nc;
        rows->cap = cap;
    }
    memcpy(rows->q + DOF * rows->n, q, sizeof(double) * DOF);
    rows->code[rows->n++] = code;
    return 0;
}

static void rows_free(Rows *rows)
{
    free(rows->q);
    free(rows->code);
}

typedef struct {
    double *v;
    Py_ssize_t n, cap;
} Options;

static int options_add(Options *o, double v)
{
    if (o->n == o->cap) {
        Py_ssize_t cap = o->cap ? 2 * o->cap : 16;
        double *nv = realloc(o->v, sizeof(double) * cap);
        if (nv == NULL)
            return -1;
        o->v = nv, o->cap = cap;
    }
    o->v[o->n++] = v;
    return 0;
}

static Py_ssize_t bisect_right(const double *a, Py_ssize_t n, double x)
{
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (x < a[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* The options of one value on one axis, as turns_of_each finds them: 0 if none, else their number
 * (written to o). */
static int axis_options(const Axis *axis, double value, Options *o)
{
    o->n = 0;
    if (axis->finite) {
        Py_ssize_t at = bisect_right(axis->cuts, axis->ncuts, value);
        int kind = axis->kind[at];
        if (kind == OPT_ONE)
            return options_add(o, value + axis->values[axis->start[at]]) < 0 ? -1 : 1;
        if (kind == OPT_MANY) {
            for (Py_ssize_t i = 0; i < axis->count[at]; i++) {
                if (options_add(o, value + axis->values[axis->start[at] + i]) < 0)
                    return -1;
            }
            return (int)o->n;
        }
        if (kind == OPT_NONE)
            return 0;
    }
    if (!isfinite(value))
        return 0;
    if (!axis->finite)
        return options_add(o, value) < 0 ? -1 : 1;
    const double lo = axis->lo, hi = axis->hi, hi_t = axis->hi_t;
    double k = ceil((axis->lo_t - value) / TWO_PI);
    while (value + TWO_PI * k <= hi_t) {
        double v = value + TWO_PI * k;
        v = lo > v ? lo : v;
        if (options_add(o, hi < v ? hi : v) < 0)
            return -1;
        k += 1.0;
    }
    return (int)o->n;
}

/* turns_of_each: every turn of each base solution within the limits, in order (the last axis
 * turning fastest); wrist_per_row: the label's wrist bit from each turned row's axis 5 (UR) instead
 * of the base label (OPW). */
static int expand_turns(const Kernel *k, const Rows *base, int wrist_per_row, Rows *out)
{
    Options opt[DOF] = {{0}};
    int status = -1;
    for (Py_ssize_t r = 0; r < base->n; r++) {
        const double *q = base->q + DOF * r;
        int counts[DOF], none = 0;
        for (int j = 0; j < DOF; j++) {
            int found = axis_options(&k->axis[j], q[j], &opt[j]);
            if (found < 0)
                goto done;
            if (found == 0) {
                none = 1;
                break;
            }
            counts[j] = found;
        }
        if (none)
            continue;
        int at[DOF] = {0};
        for (;;) {
            double turned[DOF];
            for (int j = 0; j < DOF; j++)
                turned[j] = opt[j].v[at[j]];
            int code = base->code[r];
            if (wrist_per_row)
                code = (code & 6) + (k->flip_sign * turned[4] + k->flip_offset < 0.0);
            if (rows_add(out, turned, code) < 0)
                goto done;
            int j = DOF - 1;
            while (j >= 0 && ++at[j] == counts[j])
                at[j--] = 0;
            if (j < 0)
                break;
        }
    }
    status = 0;
done:
    for (int j = 0; j < DOF; j++)
        free(opt[j].v);
    return status;
}

/* robot._nearest_first's order: by squared distance to near, summed axis after axis; stable. */
static int nearest_order(const Rows *rows, const double *near, Py_ssize_t *order)
{
    Py_ssize_t n = rows->n;
    double *dist = malloc(sizeof(double) * (n + 1));
    Py_ssize_t *tmp = malloc(sizeof(Py_ssize_t) * (n + 1));
    if (dist == NULL || tmp == NULL) {
        free(dist);
        free(tmp);
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        const double *q = rows->q + DOF * i;
        double d0 = q[0] - near[0], d1 = q[1] - near[1], d2 = q[2] - near[2], d3 = q[3] - near[3],
               d4 = q[4] - near[4], d5 = q[5] - near[5];
        dist[i] = d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3 + d4 * d4 + d5 * d5;
        order[i] = i;
    }
    /* bottom-up merge sort: the left run wins ties (as Python's sort, which compares with < only) */
    for (Py_ssize_t width = 1; width < n; width *= 2) {
        for (Py_ssize_t lo = 0; lo < n; lo += 2 * width) {
            Py_ssize_t mid = lo + width < n ? lo + width : n, hi = lo + 2 * width < n ? lo + 2 * width : n;
            Py_ssize_t i = lo, j = mid, t = lo;
            while (i < mid && j < hi)
                tmp[t++] = dist[order[j]] < dist[order[i]] ? order[j++] : order[i++];
            while (i < mid)
                tmp[t++] = order[i++];
            while (j < hi)
                tmp[t++] = order[j++];
        }
        memcpy(order, tmp, sizeof(Py_ssize_t) * n);
    }
    free(dist);
    free(tmp);
    return 0;
}

/* The answer: sorted, (bytearray of n * 6 float64, tuple of labels); unsorted, ([q tuples], [labels]). */
static PyObject *answer(const Kernel *k, const Rows *rows, const double *near, int sort)
{
    Py_ssize_t n = rows->n;
    for (int i = 0; i < 8; i++) {
        if (k->labels[i] == NULL) {
            PyErr_SetString(PyExc_ValueError, "the kernel has no branch labels");
            return NULL;
        }
    }
    if (!sort) {
        PyObject *joints = PyList_New(n), *labels = PyList_New(n);
        if (joints == NULL || labels == NULL) {
            Py_XDECREF(joints);
            Py_XDECREF(labels);
            return NULL;
        }
        for (Py_ssize_t i = 0; i < n; i++) {
            PyObject *t = joints_tuple(rows->q + DOF * i);
            if (t == NULL) {
                Py_DECREF(joints);
                Py_DECREF(labels);
                return NULL;
            }
            PyList_SET_ITEM(joints, i, t);
            PyObject *label = k->labels[rows->code[i] & 7];
            Py_INCREF(label);
            PyList_SET_ITEM(labels, i, label);
        }
        return Py_BuildValue("(NN)", joints, labels);
    }
    Py_ssize_t *order = malloc(sizeof(Py_ssize_t) * (n + 1));
    if (order == NULL)
        return PyErr_NoMemory();
    if (n > 1) {
        if (nearest_order(rows, near, order) < 0) {
            free(order);
            return PyErr_NoMemory();
        }
    }
    else if (n == 1) {
        order[0] = 0;
    }
    PyObject *joints = PyByteArray_FromStringAndSize(NULL, (Py_ssize_t)sizeof(double) * DOF * n);
    PyObject *labels = PyTuple_New(n);
    if (joints == NULL || labels == NULL) {
        free(order);
        Py_XDECREF(joints);
        Py_XDECREF(labels);
        return NULL;
    }
    double *dest = (double *)PyByteArray_AS_STRING(joints);
    for (Py_ssize_t i = 0; i < n; i++) {
        memcpy(dest + DOF * i, rows->q + DOF * order[i], sizeof(double) * DOF);
        PyObject *label = k->labels[rows->code[order[i]] & 7];
        Py_INCREF(label);
        PyTuple_SET_ITEM(labels, i, label);
    }
    free(order);
    return Py_BuildValue("(NN)", joints, labels);
}

/* opw_ik(kernel, matrix, near, within_limits, sort): Robot._ik_opw (and, sorted, _nearest_first) for
 * one pose; None if matrix or near is not a float64 buffer of the expected shape. */
static PyObject *opw_ik(PyObject *self, PyObject *args)
{
    PyObject *capsule, *matrix, *near_obj;
    int within_limits, sort;
    if (!PyArg_ParseTuple(args, "OOOpp", &capsule, &matrix, &near_obj, &within_limits, &sort))
        return NULL;
    Kernel *k = get_kernel(capsule);
    if (k == NULL)
        return NULL;
    if (within_limits && !k->has_axes) {
        PyErr_SetString(PyExc_ValueError, "the kernel has no turn axes");
        return NULL;
    }
    double m[12], near[DOF], q[8][DOF];
    int index[8];
    if (!read_matrix(matrix, m) || !read_vector(near_obj, near, DOF))
        Py_RETURN_NONE;
    int found = opw_solve_one(k->c, m, wrap(near[3]), 0, index, q);
    double base_q[8 * DOF];
    int base_code[8];
    Rows base = {base_q, base_code, 0, 8};
    for (int s = 0; s < found; s++) {
        const double *cand = q[s];
        int duplicate = 0;
        for (Py_ssize_t i = 0; i < base.n && !duplicate; i++) {
            const double *kept = base_q + DOF * i;
            duplicate = fabs(cand[3] - kept[3]) <= 2e-8 && fabs(cand[2] - kept[2]) <= 2e-8 &&
                        same_solution(cand, kept);
        }
        if (duplicate)
            continue;
        memcpy(base_q + DOF * base.n, cand, sizeof(double) * DOF);
        base_code[base.n++] = k->arm_bits[index[s]] + (k->flip_sign * cand[4] + k->flip_offset < 0.0);
    }
    if (!within_limits)
        return answer(k, &base, near, sort);
    Rows all = {NULL, NULL, 0, 0};
    PyObject *result = NULL;
    if (expand_turns(k, &base, 0, &all) < 0)
        PyErr_NoMemory();
    else
        result = answer(k, &all, near, sort);
    rows_free(&all);
    return result;
}

/* turns(kernel, rows, codes, near, sort): turns_of_each over given base solutions (sequences of 6
 * floats) with their codes, the wrist bit of each turned row from its axis 5 (Robot._ik_ur), then
 * sorted nearest first or not; None if near is not a float64 vector of 6. */
static PyObject *turns(PyObject *self, PyObject *args)
{
    PyObject *capsule, *rows_obj, *codes_obj, *near_obj;
    int sort;
    if (!PyArg_ParseTuple(args, "OOOOp", &capsule, &rows_obj, &codes_obj, &near_obj, &sort))
        return NULL;
    Kernel *k = get_kernel(capsule);
    if (k == NULL)
        return NULL;
    if (!k->has_axes) {
        PyErr_SetString(PyExc_ValueError, "the kernel has no turn axes");
        return NULL;
    }
    double near[DOF];
    if (!read_vector(near_obj, near, DOF))
        Py_RETURN_NONE;
    PyObject *rows_fast = PySequence_Fast(rows_obj, "rows");
    if (rows_fast == NULL)
        return NULL;
    PyObject *codes_fast = PySequence_Fast(codes_obj, "codes");
    if (codes_fast == NULL) {
        Py_DECREF(rows_fast);
        return NULL;
    }
    Rows base = {NULL, NULL, 0, 0}, all = {NULL, NULL, 0, 0};
    PyObject *result = NULL;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(rows_fast);
    if (PySequence_Fast_GET_SIZE(codes_fast) != n) {
        PyErr_SetString(PyExc_ValueError, "turns: one code per row");
        goto done;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        double q[DOF];
        if (read_doubles(PySequence_Fast_GET_ITEM(rows_fast, i), q, DOF, "a row of joints") < 0)
            goto done;
        long code = PyLong_AsLong(PySequence_Fast_GET_ITEM(codes_fast, i));
        if (code == -1 && PyErr_Occurred())
            goto done;
        if (rows_add(&base, q, (int)code) < 0) {
            PyErr_NoMemory();
            goto done;
        }
    }
    if (expand_turns(k, &base, 1, &all) < 0) {
        PyErr_NoMemory();
        goto done;
    }
    result = answer(k, &all, near, sort);
done:
    rows_free(&base);
    rows_free(&all);
    Py_DECREF(rows_fast);
    Py_DECREF(codes_fast);
    return result;
}

/* -- batched forward kinematics (olp.robot.batch.joint_frames) ----------------------------------- */


/* The products of joint_frames as numpy computes them here (its matmul through OpenBLAS, whose
 * kernels fuse multiply-adds): explicit fma() in the same order, so the compiled walk gives numpy's
 * numbers to the last bit on such a machine (elsewhere within a few ulp; fma() is exact everywhere).
 * a @ b, row-major 3x3: each element fma(a2, b2, fma(a1, b1, fma(a0, b0, 0.0))); a @ v (numpy's
 * (N, 3, 3) @ (3,)): fma(a2, v2, fma(a0, v0, fma(a1, v1, 0.0))) (the sums start from +0, which
 * decides the sign of a zero). The walk is written once (WALK) and built
 * twice: plain (fma() from libm) and, on x86 with GCC or Clang, for CPUs with FMA instructions
 * (the same exact operation, inline; chosen at run time, so the build flags stay portable). */
#define MAT3_MUL(a, b, out)                                                                          \
    for (int r_ = 0; r_ < 3; r_++)                                                                   \
        for (int c_ = 0; c_ < 3; c_++)                                                               \
            (out)[3 * r_ + c_] = fma((a)[3 * r_ + 2], (b)[6 + c_],                                   \
                                     fma((a)[3 * r_ + 1], (b)[3 + c_], fma((a)[3 * r_], (b)[c_], 0.0)));
#define MAT3_VEC(a, v, out)                                                                          \
    for (int r_ = 0; r_ < 3; r_++)                                                                   \
        (out)[r_] = fma((a)[3 * r_ + 2], (v)[2], fma((a)[3 * r_], (v)[0], fma((a)[3 * r_ + 1], (v)[1], 0.0)));

/* the walk down the chain of joint_frames for n samples (STEP values per joint, see above) */
#define WALK(name, attribute)                                                                        \
    attribute static void name(const double *st, Py_ssize_t dof, Py_ssize_t n, const double *qs,     \
                               double *org, double *ax, double *fl)                                  \
    {                                                                                                \
        const double *end_rot = st + dof * STEP, *end_pos = end_rot + 9;                             \
        for (Py_ssize_t s = 0; s < n; s++) {                                                         \
            const double *q = qs + s * dof;                                                          \
            double *o = org + s * dof * 3, *a = ax + s * dof * 3, *f = fl + 16 * s;                  \
            double rot[9], pos[3] = {0.0, 0.0, 0.0}, local[9], tmp[9], v[3];                         \
            for (Py_ssize_t i = 0; i < dof; i++) {                                                   \
                const double *step = st + i * STEP;                                                  \
                const double *offset = step, *axis = step + 3, *a0 = step + 6, *a1 = step + 15;      \
                const double *a2 = step + 24;                                                        \
                int prismatic = step[33] != 0.0;                                                     \
                if (prismatic) {                                                                     \
                    memcpy(local, a0, sizeof(local));                                                \
                }                                                                                    \
                else { /* (1, sin, 1 - cos) @ (A0, A1, A2), summed as MAT3_MUL */                   \
                    double sn = sin(q[i]), cs = 1.0 - cos(q[i]);                                     \
                    for (int e = 0; e < 9; e++)                                                      \
                        local[e] = fma(cs, a2[e], fma(sn, a1[e], a0[e] + 0.0));                      \
                }                                                                                    \
                if (i == 0) {                                                                        \
                    for (int e = 0; e < 3; e++) {                                                    \
                        pos[e] = pos[e] + offset[e];                                                 \
                        a[e] = axis[e];                                                              \
                    }                                                                                \
                    memcpy(rot, local, sizeof(rot));                                                 \
                }                                                                                    \
                else {                                                                               \
                    MAT3_VEC(rot, offset, v)                                                         \
                    for (int e = 0; e < 3; e++)                                                      \
                        pos[e] = pos[e] + v[e];                                                      \
                    MAT3_VEC(rot, axis, (a + 3 * i))                                                 \
                    MAT3_MUL(rot, local, tmp)                                                        \
                    memcpy(rot, tmp, sizeof(rot));                                                   \
                }                                                                                    \
                memcpy(o + 3 * i, pos, sizeof(pos));                                                 \
                if (prismatic)                                                                       \
                    for (int e = 0; e < 3; e++)                                                      \
                        pos[e] = pos[e] + a[3 * i + e] * q[i];                                       \
            }                                                                                        \
            MAT3_MUL(rot, end_rot, tmp)                                                              \
            MAT3_VEC(rot, end_pos, v)                                                                \
            for (int r = 0; r < 3; r++) {                                                            \
                f[4 * r] = tmp[3 * r], f[4 * r + 1] = tmp[3 * r + 1], f[4 * r + 2] = tmp[3 * r + 2]; \
                f[4 * r + 3] = pos[r] + v[r];                                                        \
            }                                                                                        \
            f[12] = f[13] = f[14] = 0.0;                                                             \
            f[15] = 1.0;                                                                             \
        }                                                                                            \
    }

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define FMA_TARGET __attribute__((target("fma")))
static int use_fma(void) { return __builtin_cpu_supports("fma"); }
#else
#define FMA_TARGET
static int use_fma(void) { return 0; }
#endif
/* a function of these macros built twice, name_plain and name_fma; DISPATCH calls the one to run */
#define BUILD_BOTH(M, name) M(name##_plain, ) M(name##_fma, FMA_TARGET)
#define DISPATCH(name, ...) (use_fma() ? name##_fma(__VA_ARGS__) : name##_plain(__VA_ARGS__))

/* tcp = f @ tool for 4x4 row-major (numpy's (N, 4, 4) @ (4, 4)): fma(a3, b3, fma(a2, b2, fma(a1, b1,
 * fma(a0, b0, 0.0)))) */
#define TOOL_PRODUCT(f, tool, tcp)                                                                   \
    for (int r_ = 0; r_ < 4; r_++)                                                                   \
        for (int c_ = 0; c_ < 4; c_++)                                                               \
            (tcp)[4 * r_ + c_] = fma((f)[4 * r_ + 3], (tool)[12 + c_],                               \
                                     fma((f)[4 * r_ + 2], (tool)[8 + c_],                            \
                                         fma((f)[4 * r_ + 1], (tool)[4 + c_], fma((f)[4 * r_], (tool)[c_], 0.0))));

/* one joint's column of the TCP Jacobian, its six entries `stride` apart: (axis x (tcp - origin),
 * axis) for a revolute joint, (axis, zero) for a prismatic one (zeros signed as axis * 0.0 where
 * `signed_zero`, as batch.tcp_jacobian's numpy gives them, else 0.0) */
#define JACOBIAN_COLUMN(a, o, tcp, prismatic, signed_zero, out, stride)                              \
    if (prismatic) {                                                                                 \
        (out)[0] = (a)[0], (out)[(stride)] = (a)[1], (out)[2 * (stride)] = (a)[2];                   \
        for (int k_ = 0; k_ < 3; k_++)                                                               \
            (out)[(3 + k_) * (stride)] = (signed_zero) ? (a)[k_] * 0.0 : 0.0;                        \
    }                                                                                                \
    else {                                                                                           \
        const double d0_ = (tcp)[3] - (o)[0], d1_ = (tcp)[7] - (o)[1], d2_ = (tcp)[11] - (o)[2];     \
        (out)[0] = (a)[1] * d2_ - (a)[2] * d1_;                                                      \
        (out)[(stride)] = (a)[2] * d0_ - (a)[0] * d2_;                                               \
        (out)[2 * (stride)] = (a)[0] * d1_ - (a)[1] * d0_;                                           \
        (out)[3 * (stride)] = (a)[0], (out)[4 * (stride)] = (a)[1], (out)[5 * (stride)] = (a)[2];   \
    }

BUILD_BOTH(WALK, walk)

/* batch.tcp_jacobian from the walk's results: tcp = flange @ tool (numpy's (N, 4, 4) @ (4, 4):
 * fma(a3, b3, fma(a2, b2, fma(a1, b1, fma(a0, b0, 0.0))))), and per joint the rows of the Jacobian as
 * numpy builds them: (axis x (tcp - origin), axis) for a revolute joint, (axis, axis * 0) for a
 * prismatic one; jac (N, dof, 6), the transpose of the (N, 6, dof) answer. */
#define TCP_JACOBIAN(name, attribute)                                                                \
    attribute static void name(const double *st, Py_ssize_t dof, Py_ssize_t n, const double *tool,   \
                               const double *org, const double *ax, const double *fl, double *tcp,   \
                               double *jac)                                                          \
    {                                                                                                \
        for (Py_ssize_t s = 0; s < n; s++) {                                                         \
            const double *f = fl + 16 * s;                                                           \
            double *t = tcp + 16 * s;                                                                \
            TOOL_PRODUCT(f, tool, t)                                                                 \
            for (Py_ssize_t i = 0; i < dof; i++) {                                                   \
                const double *a = ax + (s * dof + i) * 3, *o = org + (s * dof + i) * 3;              \
                double *row = jac + (s * dof + i) * 6;                                               \
                JACOBIAN_COLUMN(a, o, t, st[i * STEP + 33] != 0.0, 1, row, 1)                        \
            }                                                                                        \
        }                                                                                            \
    }

BUILD_BOTH(TCP_JACOBIAN, tcp_jacobian)

/* tcp_jacobian(steps, tool, origins, axes, flange, tcp, jac): chain_frames' results (N, dof, 3),
 * (N, dof, 3), (N, 4, 4) and the tool (4, 4) into tcp (N, 4, 4) and jac (N, dof, 6). */
static PyObject *tcp_jacobian(PyObject *self, PyObject *args)
{
    Py_buffer views[7];
    Py_ssize_t dof = argument_buffers(args, views, 7, 2, "tcp_jacobian");
    if (dof < 0)
        return NULL;
    PyObject *result = NULL;
    Py_ssize_t n = views[4].len / (Py_ssize_t)(16 * sizeof(double));
    const Py_ssize_t d = sizeof(double);
    if (views[1].len != 16 * d || views[2].len != n * dof * 3 * d || views[3].len != n * dof * 3 * d ||
        views[5].len != n * 16 * d || views[6].len != n * dof * 6 * d) {
        PyErr_SetString(PyExc_ValueError,
                        "tcp_jacobian: float64 steps, (4,4), (N,dof,3), (N,dof,3), (N,4,4), (N,4,4), (N,dof,6) expected");
        goto done;
    }
    Py_BEGIN_ALLOW_THREADS
    DISPATCH(tcp_jacobian, views[0].buf, dof, n, views[1].buf, views[2].buf, views[3].buf, views[4].buf,
             views[5].buf, views[6].buf);
    Py_END_ALLOW_THREADS
    result = Py_None;
    Py_INCREF(result);
done:
    release_buffers(views, 7);
    return result;
}

/* batch.tcp_jacobian_one: its walk with 2-D products (numpy's 3x3 @ 3 and 3x3 @ 3x3 sum as the
 * batched ones above), a joint's turn a0 + sin q a1 + (1 - cos q) a2 element by element as numpy
 * does it (no fused multiply-add), tcp = flange @ tool; jac (6, dof) rows v then w. */
#define TCP_JACOBIAN_ONE(name, attribute)                                                            \
    attribute static void name(const double *st, Py_ssize_t dof, const double *q, const double *tool, \
                               double *tcp, double *jac)                                             \
    {                                                                                                \
        double rot[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}, pos[3] = {0.0, 0.0, 0.0};     \
        double local[9], tmp[9], v[3], f[16], org[3 * 16], ax[3 * 16];                               \
        for (Py_ssize_t i = 0; i < dof; i++) {                                                       \
            const double *step = st + i * STEP;                                                      \
            const double *offset = step, *axis = step + 3, *a0 = step + 6, *a1 = step + 15;          \
            const double *a2 = step + 24;                                                            \
            MAT3_VEC(rot, offset, v)                                                                 \
            for (int e = 0; e < 3; e++)                                                              \
                pos[e] = pos[e] + v[e];                                                              \
            memcpy(org + 3 * i, pos, sizeof(pos));                                                   \
            MAT3_VEC(rot, axis, (ax + 3 * i))                                                        \
            if (step[33] != 0.0) {                                                                   \
                MAT3_MUL(rot, a0, tmp)                                                               \
                for (int e = 0; e < 3; e++)                                                          \
                    pos[e] = pos[e] + ax[3 * i + e] * q[i];                                          \
            }                                                                                        \
            else {                                                                                   \
                const double sn = sin(q[i]), cs = 1.0 - cos(q[i]);                                   \
                for (int e = 0; e < 9; e++) {                                                        \
                    const double first = a0[e] + sn * a1[e];                                         \
                    local[e] = first + cs * a2[e];                                                   \
                }                                                                                    \
                MAT3_MUL(rot, local, tmp)                                                            \
            }                                                                                        \
            memcpy(rot, tmp, sizeof(rot));                                                           \
        }                                                                                            \
        MAT3_MUL(rot, (st + dof * STEP), tmp)                                                        \
        MAT3_VEC(rot, (st + dof * STEP + 9), v)                                                      \
        for (int r = 0; r < 3; r++) {                                                                \
            f[4 * r] = tmp[3 * r], f[4 * r + 1] = tmp[3 * r + 1], f[4 * r + 2] = tmp[3 * r + 2];     \
            f[4 * r + 3] = pos[r] + v[r];                                                            \
        }                                                                                            \
        f[12] = f[13] = f[14] = 0.0;                                                                 \
        f[15] = 1.0;                                                                                 \
        TOOL_PRODUCT(f, tool, tcp)                                                                   \
        for (Py_ssize_t i = 0; i < dof; i++) {                                                       \
            JACOBIAN_COLUMN((ax + 3 * i), (org + 3 * i), tcp, st[i * STEP + 33] != 0.0, 0,           \
                            (jac + i), dof)                                                          \
        }                                                                                            \
    }

BUILD_BOTH(TCP_JACOBIAN_ONE, tcp_jacobian_one)

/* tcp_jacobian_one(steps, q, tool, tcp, jac): one joint vector (dof,) and the tool (4, 4) into tcp
 * (4, 4) and jac (6, dof); at most 16 joints. */
static PyObject *tcp_jacobian_one(PyObject *self, PyObject *args)
{
    Py_buffer views[5];
    Py_ssize_t dof = argument_buffers(args, views, 5, 2, "tcp_jacobian_one");
    if (dof < 0)
        return NULL;
    PyObject *result = NULL;
    const Py_ssize_t d = sizeof(double);
    if (dof > 16 || views[1].len != dof * d || views[2].len != 16 * d || views[3].len != 16 * d ||
        views[4].len != 6 * dof * d) {
        PyErr_SetString(PyExc_ValueError, "tcp_jacobian_one: float64 steps, (dof,), (4,4), (4,4), (6,dof) expected");
        goto done;
    }
    DISPATCH(tcp_jacobian_one, views[0].buf, dof, views[1].buf, views[2].buf, views[3].buf, views[4].buf);
    result = Py_None;
    Py_INCREF(result);
done:
    release_buffers(views, 5);
    return result;
}

/* chain_frames(steps, q, origins, axes, flange): batch._Prepared.packed (dof * STEP + 12: the steps,
 * then the end rotation 9 and position 3), joints (N, dof), into origins (N, dof, 3), axes
 * (N, dof, 3) and flange (N, 4, 4): joint_frames' walk down the chain, sample by sample. */
static PyObject *chain_frames(PyObject *self, PyObject *args)
{
    Py_buffer views[5];
    Py_ssize_t dof = argument_buffers(args, views, 5, 3, "chain_frames");
    if (dof < 0)
        return NULL;
    Py_buffer steps = views[0], joints = views[1], origins = views[2], axes = views[3], flange = views[4];
    PyObject *result = NULL;
    Py_ssize_t n = joints.len / (Py_ssize_t)(dof * sizeof(double));
    if (joints.len != n * dof * (Py_ssize_t)sizeof(double) ||
        origins.len != n * dof * 3 * (Py_ssize_t)sizeof(double) ||
        axes.len != n * dof * 3 * (Py_ssize_t)sizeof(double) || flange.len != n * 16 * (Py_ssize_t)sizeof(double)) {
        PyErr_SetString(PyExc_ValueError, "chain_frames: float64 steps, (N,dof), (N,dof,3), (N,dof,3), (N,4,4) expected");
        goto done;
    }
    Py_BEGIN_ALLOW_THREADS
    DISPATCH(walk, steps.buf, dof, n, joints.buf, origins.buf, axes.buf, flange.buf);
    Py_END_ALLOW_THREADS
    result = Py_None;
    Py_INCREF(result);
done:
    release_buffers(views, 5);
    return result;
}

/* -- following a path on one branch (olp.motion.tracking._follow_closed_form) ------------------------ */

/* numpy's 2-norm over a row of fewer than 8 numbers: the squares summed from +0 in order */
static double row_norm(const double *a, const double *b, Py_ssize_t dof, int wrapped)
{
    double s = 0.0;
    for (Py_ssize_t j = 0; j < dof; j++) {
        const double d = wrapped ? wrap(a[j] - b[j]) : a[j] - b[j];
        s += d * d;
    }
    return sqrt(s);
}

/* follow_track(sols, q_start, q): _follow_closed_form's numpy after the batch IK, sample by sample.
 * sols (N, 8, dof) (NaN where out of reach), q_start (dof,), q (N, dof) written. Returns (b, lost, flip):
 * the branch nearest the start (-1: the start is out of reach, q untouched), the first sample off that
 * branch and the first where another branch is nearer the sample before than the path's step (-1:
 * none). The same operations as the numpy code: steps wrapped, summed up in order from q_start's
 * sample, norms over rows of squares from +0 (dof < 8, so numpy sums them in order too). */
static PyObject *follow_track(PyObject *self, PyObject *args)
{
    Py_buffer views[3];
    if (float_buffers(args, views, 3, 1, "follow_track") < 0)
        return NULL;
    PyObject *result = NULL;
    const Py_ssize_t d = sizeof(double), dof = views[1].len / d, n = dof > 0 ? views[2].len / (dof * d) : 0;
    if (dof < 1 || dof > 7 || n < 1 || views[2].len != n * dof * d || views[0].len != n * 8 * dof * d) {
        PyErr_SetString(PyExc_ValueError, "follow_track: float64 (N,8,dof), (dof,), (N,dof) expected, dof < 8");
        goto done;
    }
    const double *sols = views[0].buf, *q0 = views[1].buf;
    double *q = views[2].buf;
    Py_ssize_t b = -1, lost = -1, flip = -1;
    /* np.argmin of the start distances (inf where out of reach; the first NaN wins, as numpy's) */
    double best = 0.0;
    int finite = 0;
    for (Py_ssize_t j = 0; j < 8; j++) {
        const double *row = sols + j * dof;
        const double v = isnan(row[0]) ? INFINITY : row_norm(row, q0, dof, 1);
        finite |= isfinite(v);
        if (b < 0 || (!isnan(best) && (isnan(v) || v < best))) {
            b = j;
            best = v;
        }
    }
    if (!finite) {
        result = Py_BuildValue("nnn", (Py_ssize_t)-1, (Py_ssize_t)-1, (Py_ssize_t)-1);
        goto done;
    }
    double sum[8] = {0}, track_prev[8], track[8];
    memcpy(track_prev, q0, dof * d);
    for (Py_ssize_t k = 0; k < n; k++) {
        const double *row = sols + (k * 8 + b) * dof;
        if (lost < 0 && isnan(row[0]))
            lost = k;
        if (lost < 0)
            memcpy(track, row, dof * d);
        else if (k == lost)
            memcpy(track, track_prev, dof * d); /* from here on the last sample on the branch (or the start) */
        const double *prev = k ? q + (k - 1) * dof : q0;
        double *out = q + k * dof;
        for (Py_ssize_t j = 0; j < dof; j++) {
            const double step = wrap(track[j] - track_prev[j]);
            sum[j] = k ? sum[j] + step : step; /* np.cumsum */
            out[j] = q0[j] + sum[j];
        }
        memcpy(track_prev, track, dof * d);
        if (flip >= 0)
            continue;
        /* the nearest of the other branches to the sample before (np.min: a NaN wins) against the step */
        double other = INFINITY;
        for (Py_ssize_t j = 0; j < 8; j++) {
            if (j == b)
                continue;
            const double *alt = sols + (k * 8 + j) * dof;
            const double v = isnan(alt[0]) ? INFINITY : row_norm(alt, prev, dof, 1);
            if (!isnan(other) && (isnan(v) || v < other))
                other = v;
        }
        if (other < row_norm(out, prev, dof, 0) - 1e-9)
            flip = k;
    }
    result = Py_BuildValue("nnn", b, lost, flip);
done:
    release_buffers(views, 3);
    return result;
}

/* -- checking a path (olp.robot.batch.singularity_measures, olp.motion.tracking._check) ---------------- */

/* path_check(q, origins, axes, flange, params, lower, upper, measures): the singularity measures of
 * batch.singularity_measures for joints q (N, dof) from joint_frames' origins and axes (N, dof, 3) and
 * flanges (N, 4, 4) into measures (N, 3: wrist rad, shoulder m, elbow rad), and _check's joint tests:
 * returns (jump, limit), the first sample whose largest step from the one before exceeds max_step and
 * the first beyond a limit by more than 1e-9 (-1: none; a NaN passes both, as in numpy). params:
 * [max_step, opw (0/1), the wrist centre in the flange (3), opw s3, opw elbow_stretched, the wrist
 * angle's constants (3; NaN for fewer than 6 axes)]. The measures are numpy's formulas (within an
 * ulp or two of them: they are compared with tolerances, not passed on). */
static PyObject *path_check(PyObject *self, PyObject *args)
{
    Py_buffer views[8];
    if (float_buffers(args, views, 8, 1, "path_check") < 0)
        return NULL;
    PyObject *result = NULL;
    const Py_ssize_t d = sizeof(double), dof = views[5].len / d, n = dof > 0 ? views[0].len / (dof * d) : 0;
    if (dof < 3 || n < 1 || views[0].len != n * dof * d || views[1].len != n * dof * 3 * d ||
        views[2].len != n * dof * 3 * d || views[3].len != n * 16 * d || views[4].len != 10 * d ||
        views[6].len != dof * d || views[7].len != n * 3 * d) {
        PyErr_SetString(PyExc_ValueError, "path_check: float64 (N,dof), (N,dof,3) twice, (N,4,4), (10,), (dof,) "
                                          "twice, (N,3) expected, dof >= 3");
        goto done;
    }
    const double *q = views[0].buf, *org = views[1].buf, *ax = views[2].buf, *fl = views[3].buf, *par = views[4].buf;
    const double *lower = views[5].buf, *upper = views[6].buf;
    double *out = views[7].buf;
    const double max_step = par[0], *w = par + 2;
    const int opw = par[1] != 0.0, wrist = dof >= 6;
    Py_ssize_t jump = -1, limit = -1;
    for (Py_ssize_t k = 0; k < n; k++) {
        const double *qk = q + k * dof, *o = org + k * dof * 3, *a = ax + k * dof * 3, *f = fl + 16 * k;
        double centre[3];
        for (int r = 0; r < 3; r++) {
            if (opw)
                centre[r] = f[4 * r + 3] + (f[4 * r] * w[0] + f[4 * r + 1] * w[1] + f[4 * r + 2] * w[2]);
            else
                centre[r] = dof >= 5 ? o[12 + r] : f[4 * r + 3];
        }
        const double len = sqrt(0.0 + a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        double d1[3], off[3], s = 0.0, sq = 0.0;
        for (int r = 0; r < 3; r++) {
            d1[r] = a[r] / len;
            off[r] = centre[r] - o[r];
            s += off[r] * d1[r];
        }
        for (int r = 0; r < 3; r++) {
            const double e = off[r] - s * d1[r];
            sq += e * e;
        }
        double elbow;
        if (opw) {
            const double v = -par[5] * qk[2] - par[6];
            elbow = fabs(py_mod(v + PI, 2 * PI) - PI);
            elbow = fmin(elbow, PI - elbow);
            if (isnan(v))
                elbow = v;
        }
        else {
            double up[3], fore[3];
            for (int r = 0; r < 3; r++) {
                up[r] = o[6 + r] - o[3 + r];
                fore[r] = centre[r] - o[6 + r];
            }
            const double c = (0.0 + up[0] * fore[0] + up[1] * fore[1] + up[2] * fore[2]) /
                             (sqrt(0.0 + up[0] * up[0] + up[1] * up[1] + up[2] * up[2]) *
                              sqrt(0.0 + fore[0] * fore[0] + fore[1] * fore[1] + fore[2] * fore[2]));
            elbow = isnan(c) ? c : acos(fmin(fabs(c), 1.0));
        }
        double wrist_angle = INFINITY;
        if (wrist) {
            const double c = cos(qk[4]), sn = sin(qk[4]);
            const double dot = par[7] * c + par[8] * sn + par[9] * (1 - c);
            wrist_angle = isnan(dot) ? dot : acos(fmin(fabs(dot), 1.0));
        }
        out[3 * k] = wrist_angle;
        out[3 * k + 1] = sqrt(sq);
        out[3 * k + 2] = elbow;
        if (jump < 0 && k > 0) {
            double most = 0.0;
            int nan = 0;
            for (Py_ssize_t j = 0; j < dof; j++) {
                const double step = fabs(qk[j] - qk[j - dof]);
                nan |= isnan(step);
                most = step > most ? step : most;
            }
            if (!nan && most > max_step)
                jump = k;
        }
        if (limit < 0) {
            for (Py_ssize_t j = 0; j < dof; j++) {
                if (qk[j] < lower[j] - 1e-9 || qk[j] > upper[j] + 1e-9) {
                    limit = k;
                    break;
                }
            }
        }
    }
    result = Py_BuildValue("nn", jump, limit);
done:
    release_buffers(views, 8);
    return result;
}

/* -- the joined cubic spline (olp.motion.curves.joined_spline) ------------------------------------- */

/* joined_spline's slope at an end sample j from it and its two neighbours (curves._end_slope) */
static void end_slope(const double *x, const double *y, Py_ssize_t n, Py_ssize_t d, Py_ssize_t j, double *out)
{
    if (n == 2) {
        for (Py_ssize_t k = 0; k < d; k++)
            out[k] = (y[d + k] - y[k]) / (x[1] - x[0]);
        return;
    }
    const Py_ssize_t k0 = j, k1 = j ? j - 1 : 1, k2 = j ? j - 2 : 2;
    const double h1 = x[k1] - x[k0], h2 = x[k2] - x[k1];
    const double a = -(2 * h1 + h2) / (h1 * (h1 + h2)), b = (h1 + h2) / (h1 * h2), c = h1 / (h2 * (h1 + h2));
    for (Py_ssize_t k = 0; k < d; k++)
        out[k] = a * y[k0 * d + k] + b * y[k1 * d + k] - c * y[k2 * d + k];
}

/* joined_spline(x, y, fixed, slopes, coefficients): curves.joined_spline's pieces for x (n,) and y
 * (n, d): the knots `fixed` (k,) (as floats) clamped to `slopes` (k, d), the ends without one to
 * _end_slope's, C2 elsewhere; the slopes from LAPACK's gtsv (reference DGTSV: partial pivoting, the
 * same operations), coefficients (4, n - 1, d) written as the numpy code makes them. Returns 0, or
 * the (1-based) row where gtsv meets a zero pivot. */
static PyObject *joined_spline(PyObject *self, PyObject *args)
{
    Py_buffer views[5];
    if (float_buffers(args, views, 5, 1, "joined_spline") < 0)
        return NULL;
    PyObject *result = NULL;
    double *work = NULL;
    const Py_ssize_t sz = sizeof(double), n = views[0].len / sz, nk = views[2].len / sz;
    const Py_ssize_t d = n > 0 ? views[1].len / (n * sz) : 0;
    if (n < 2 || d < 1 || views[1].len != n * d * sz || views[3].len != nk * d * sz ||
        views[4].len != 4 * (n - 1) * d * sz) {
        PyErr_SetString(PyExc_ValueError, "joined_spline: float64 (n,), (n,d), (k,), (k,d), (4,n-1,d) expected");
        goto done;
    }
    const double *x = views[0].buf, *y = views[1].buf, *fixed = views[2].buf, *given = views[3].buf;
    double *c = views[4].buf;
    /* h, delta, the bands (dl, dm, du: gtsv's), the right-hand sides (n, d) and the slopes m */
    work = calloc((size_t)(n * 4 + n * d * 3 + d), sizeof(double));
    if (!work) {
        PyErr_NoMemory();
        goto done;
    }
    double *h = work, *dl = h + n, *dm = dl + n, *du = dm + n, *delta = du + n, *m = delta + n * d, *end = m + n * d;
    unsigned char *is_fixed = (unsigned char *)(end + d); /* n bytes in the room of the last n * d doubles */
    memset(is_fixed, 0, (size_t)n);
    for (Py_ssize_t i = 0; i + 1 < n; i++) {
        h[i] = x[i + 1] - x[i];
        for (Py_ssize_t k = 0; k < d; k++)
            delta[i * d + k] = (y[(i + 1) * d + k] - y[i * d + k]) / h[i];
    }
    for (Py_ssize_t i = 1; i + 1 < n; i++) {
        dm[i] = 2.0 * (h[i - 1] + h[i]);
        du[i] = h[i - 1]; /* the coefficient of m_i+1 in row i */
        dl[i - 1] = h[i]; /* of m_i-1 in row i */
        for (Py_ssize_t k = 0; k < d; k++)
            m[i * d + k] = 3.0 * (h[i] * delta[(i - 1) * d + k] + h[i - 1] * delta[i * d + k]);
    }
    for (Py_ssize_t f = 0; f < nk; f++) { /* a given slope: the row becomes m_j = slope */
        const Py_ssize_t j = (Py_ssize_t)fixed[f];
        if (j < 0 || j >= n || (double)j != fixed[f]) {
            PyErr_SetString(PyExc_ValueError, "joined_spline: knot index out of range");
            goto done;
        }
        is_fixed[j] = 1;
        dm[j] = 1.0;
        if (j + 1 < n)
            du[j] = 0.0;
        if (j >= 1)
            dl[j - 1] = 0.0;
        memcpy(m + j * d, given + f * d, d * sz);
    }
    for (int e = 0; e < 2; e++) { /* the ends without a slope: estimated from three samples */
        const Py_ssize_t j = e ? n - 1 : 0;
        if (is_fixed[j])
            continue;
        end_slope(x, y, n, d, j, end);
        dm[j] = 1.0;
        if (j + 1 < n)
            du[j] = 0.0;
        if (j >= 1)
            dl[j - 1] = 0.0;
        memcpy(m + j * d, end, d * sz);
    }
    Py_ssize_t info = 0;
    if (n > 2) { /* DGTSV, the elimination with partial pivoting and the back substitution, for all d columns */
        for (Py_ssize_t i = 0; i + 1 < n && !info; i++) {
            if (fabs(dm[i]) >= fabs(dl[i])) {
                if (dm[i] != 0.0) {
                    const double fact = dl[i] / dm[i];
                    dm[i + 1] = dm[i + 1] - fact * du[i];
                    for (Py_ssize_t k = 0; k < d; k++)
                        m[(i + 1) * d + k] = m[(i + 1) * d + k] - fact * m[i * d + k];
                }
                else {
                    info = i + 1;
                }
                if (i + 2 < n)
                    dl[i] = 0.0;
            }
            else {
                const double fact = dm[i] / dl[i];
                dm[i] = dl[i];
                const double temp = dm[i + 1];
                dm[i + 1] = du[i] - fact * temp;
                if (i + 2 < n) {
                    dl[i] = du[i + 1];
                    du[i + 1] = -fact * dl[i];
                }
                du[i] = temp;
                for (Py_ssize_t k = 0; k < d; k++) {
                    const double t = m[i * d + k];
                    m[i * d + k] = m[(i + 1) * d + k];
                    m[(i + 1) * d + k] = t - fact * m[(i + 1) * d + k];
                }
            }
        }
        if (!info && dm[n - 1] == 0.0)
            info = n;
        if (info) {
            result = PyLong_FromSsize_t(info);
            goto done;
        }
        for (Py_ssize_t k = 0; k < d; k++) {
            m[(n - 1) * d + k] = m[(n - 1) * d + k] / dm[n - 1];
            m[(n - 2) * d + k] = (m[(n - 2) * d + k] - du[n - 2] * m[(n - 1) * d + k]) / dm[n - 2];
            for (Py_ssize_t i = n - 3; i >= 0; i--)
                m[i * d + k] = (m[i * d + k] - du[i] * m[(i + 1) * d + k] - dl[i] * m[(i + 2) * d + k]) / dm[i];
        }
    }
    const Py_ssize_t p = (n - 1) * d;
    for (Py_ssize_t i = 0; i + 1 < n; i++) {
        const double hi = h[i], h2 = hi * hi;
        for (Py_ssize_t k = 0; k < d; k++) {
            const Py_ssize_t e = i * d + k;
            const double m0 = m[e], m1 = m[e + d], dt = delta[e];
            c[e] = (m0 + m1 - 2.0 * dt) / h2;
            c[p + e] = (3.0 * dt - 2.0 * m0 - m1) / hi;
            c[2 * p + e] = m0;
            c[3 * p + e] = y[e];
        }
    }
    result = PyLong_FromLong(0);
done:
    free(work);
    release_buffers(views, 5);
    return result;
}

static PyMethodDef methods[] = {
    {"kernel", (PyCFunction)(void (*)(void))make_kernel, METH_VARARGS | METH_KEYWORDS,
     "kernel(constants, axes=None, flip_sign=1.0, flip_offset=0.0, arm_bits=None, labels=None): the "
     "constants of OpwGeometry.scalars (or None), ik_opw.turn_axes, axis 5's controller sign and offset, "
     "the (shoulder, elbow) code bits of the 8 OPW branches and the 8 Branch labels by code."},
    {"opw_solve", opw_solve, METH_VARARGS, "opw_solve(kernel, matrix, hint): ik_opw._solve_one, or None."},
    {"atan2_batch", atan2_batch, METH_VARARGS, "atan2_batch(y, x, out): the batch's atan2, for the tests."},
    {"opw_solve_batch", opw_solve_batch, METH_VARARGS,
     "opw_solve_batch(kernel, matrices, hints, out, ok): ik_opw.solve_batch into out and ok."},
    {"opw_ik", opw_ik, METH_VARARGS,
     "opw_ik(kernel, matrix, near, within_limits, sort): Robot.ik's OPW path for one pose, or None."},
    {"ur_solve", ur_solve, METH_VARARGS, "ur_solve(kernel, matrix, hint): ik_ur.solve, or None."},
    {"ur_base", ur_base, METH_VARARGS,
     "ur_base(kernel, matrix, hint): ik_ur.solve's joints with their shoulder and elbow bits (-1: unsure), or None."},
    {"turns", turns, METH_VARARGS,
     "turns(kernel, rows, codes, near, sort): turns_of_each and the nearest-first order, or None."},
    {"within_turns", within_turns, METH_VARARGS,
     "within_turns(q, lower, upper, ok): Robot.ik_batch's limit test, clearing ok where it fails."},
    {"ur_solve_batch", ur_solve_batch, METH_VARARGS,
     "ur_solve_batch(kernel, matrices, hints, out, ok): ik_ur.solve_batch into out and ok."},
    {"tcp_jacobian", tcp_jacobian, METH_VARARGS,
     "tcp_jacobian(steps, tool, origins, axes, flange, tcp, jac): batch.tcp_jacobian from chain_frames' results."},
    {"tcp_jacobian_one", tcp_jacobian_one, METH_VARARGS,
     "tcp_jacobian_one(steps, q, tool, tcp, jac): batch.tcp_jacobian_one into tcp and jac."},
    {"chain_frames", chain_frames, METH_VARARGS,
     "chain_frames(steps, q, origins, axes, flange): batch.joint_frames into origins, axes and flange."},
    {"follow_track", follow_track, METH_VARARGS,
     "follow_track(sols, q_start, q): tracking._follow_closed_form on the batch IK's answer: q, (branch, lost, flip)."},
    {"path_check", path_check, METH_VARARGS,
     "path_check(q, origins, axes, flange, params, lower, upper, measures): batch.singularity_measures into measures "
     "and tracking._check's first jump and limit sample."},
    {"joined_spline", joined_spline, METH_VARARGS,
     "joined_spline(x, y, fixed, slopes, coefficients): curves.joined_spline's pieces into coefficients; 0, or "
     "gtsv's zero pivot row."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ikkernel",
                                    "The compiled IK kernel of olp.robot (issue 15).", -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__ikkernel(void) { return PyModule_Create(&module); }
