/* Analytic inverse kinematics of 6R chains in C: the runtime of a generated `ik`, the
   helpers of ik.py operation for operation (emit/runtime: c_helper; pasted after
   extension.c's runtime into the extension of a module with "ik").

   The extension defines the number of solved joints KM_IK_N (6, or 3 for position only),
   the largest number of solutions KM_IK_MAX, the chain's references and limits
   (KM_IK_REF/LO/HI, KM_IK_SLIDE), KM_IK_PIVOT (1: a held joint in the middle, whose cosine
   and sine the prepared pose carries in its last row) and, after this text, km_ik_solve: its class's solver printed as straight-line code
   with the chain's constants folded in (routines/ik.py records it, emit/ik.py prints it,
   the same operations as the Python module's _ik_solve). py_ik below is the module's
   `_ik` (py_ik_direct, with KM_IK_DIRECT, its public `ik`):

   - _c._ik(T, q_near, limits, strict): T a C-contiguous native float64 ndarray (4, 4) or
     (N, 4, 4), q_near None or such an array (KM_IK_N,) (or (N, KM_IK_N) for a batch), in
     the solver's order, limits a bool. One pose: a new (K, KM_IK_N) array; a batch:
     (solutions (N, KM_IK_MAX, KM_IK_N) NaN-padded, counts (N,) intp). Arguments in another form return None (strict = 0:
     the wrapper converts them and calls again) or raise ValueError (strict = 1); a pose
     that holds NaN or is no rigid transform raises ValueError, as the Python solver
     does. km_ik_rows solves a block of poses without the GIL (a batch's loop). */

/* == section includes: nothing beyond extension.c's == */

/* == section stand-ins: not pasted, each extension defines its own == */
#include <Python.h>
#include <numpy/arrayobject.h>
#include <math.h>
#include <string.h>
#define KM_NJ 6
static const double KM_IK_REF[6] = {0};
static const double KM_IK_LO[6] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY};
static const double KM_IK_HI[6] = {INFINITY, INFINITY, INFINITY, INFINITY, INFINITY, INFINITY};
static const int KM_IK_SLIDE[6] = {0, 0, 0, 0, 0, 0};
#define KM_IK_N 6
#define KM_IK_MAX 8
#define KM_IK_PIVOT 0

/* == section runtime: pasted after the extension's constants == */
#define KM_IK_TOL 1e-9
#define KM_IK_EPS 1e-10
#define KM_IK_PI 3.141592653589793
#define KM_IK_TWO_PI 6.283185307179586

/* Every (t, cos t, sin t) with cos(t - phi) = ratio (cos phi = ca, sin phi = sa) into r:
   their count; a double root within rounding is one root. */
static inline int km_arc(double ratio, double phi, double ca, double sa, double r[2][3]) {
    if (ratio > 1.0 + KM_IK_EPS || ratio < -1.0 - KM_IK_EPS) return 0;
    if (ratio >= 1.0 - 1e-14) {
        r[0][0] = phi, r[0][1] = ca, r[0][2] = sa;
        return 1;
    }
    if (ratio <= -1.0 + 1e-14) {
        r[0][0] = phi + KM_IK_PI, r[0][1] = -ca, r[0][2] = -sa;
        return 1;
    }
    const double delta = acos(ratio), sd = sqrt((1.0 - ratio) * (1.0 + ratio));
    r[0][0] = phi + delta, r[0][1] = ca * ratio - sa * sd, r[0][2] = sa * ratio + ca * sd;
    r[1][0] = phi - delta, r[1][1] = ca * ratio + sa * sd, r[1][2] = sa * ratio - ca * sd;
    return 2;
}

/* Every (t, cos t, sin t) with a cos t + b sin t = c (free for a family: a = b = c = 0). */
static inline int km_trig(double a, double b, double c, double free, double r[2][3]) {
    const double rad = sqrt(a * a + b * b);
    if (rad <= KM_IK_EPS) {
        if (fabs(c) > KM_IK_EPS) return 0;
        r[0][0] = free, r[0][1] = cos(free), r[0][2] = sin(free);
        return 1;
    }
    return km_arc(c / rad, atan2(b, a), a / rad, b / rad, r);
}

/* The first root of km_arc (km_trig), with 1 when there is a second (else 0). */
static inline int km_halfarc(double ratio, double phi, double ca, double sa, double r[2][4]) {
    double all[2][3];
    const int n = km_arc(ratio, phi, ca, sa, all);
    if (n) r[0][0] = all[0][0], r[0][1] = all[0][1], r[0][2] = all[0][2], r[0][3] = n - 1;
    return n ? 1 : 0;
}

static inline int km_halftrig(double a, double b, double c, double free, double r[2][4]) {
    double all[2][3];
    const int n = km_trig(a, b, c, free, all);
    if (n) r[0][0] = all[0][0], r[0][1] = all[0][1], r[0][2] = all[0][2], r[0][3] = n - 1;
    return n ? 1 : 0;
}

/* SP2's heights z (gap = z^2 nn): none, one (tangent cones) or two. */
static inline int km_cone(double gap, double size, double nn, double r[2][1]) {
    if (gap < -KM_IK_EPS * (1.0 + size)) return 0;
    if (gap <= 1e-14 * size) {
        r[0][0] = 0.0;
        return 1;
    }
    r[0][0] = sqrt(gap / nn), r[1][0] = -r[0][0];
    return 2;
}

/* SP2's first height z and whether there is a second (-z): as km_cone. */
static inline int km_halfcone(double gap, double size, double nn, double r[2][2]) {
    if (gap < -KM_IK_EPS * (1.0 + size)) return 0;
    if (gap <= 1e-14 * size) {
        r[0][0] = 0.0, r[0][1] = 0.0;
        return 1;
    }
    r[0][0] = sqrt(gap / nn), r[0][1] = 1.0;
    return 1;
}

/* Every d with d^2 + 2 b d + c = 0 (one for a double root within rounding). */
static inline int km_slide(double b, double c, double scale, double r[2][1]) {
    const double disc = b * b - c;
    if (disc < -KM_IK_EPS * (1.0 + scale)) return 0;
    const double root = sqrt(disc > 0.0 ? disc : 0.0);
    if (root > 1e-14 * (1.0 + fabs(b))) {
        r[0][0] = -b + root, r[1][0] = -b - root;
        return 2;
    }
    r[0][0] = -b;
    return 1;
}

/* x in (-pi, pi], as remainder(x, 2 pi) gives it (which keeps x of (-pi, pi] and, for
   pi < |x| < 9, is x -+ 2 pi, exact there by Sterbenz's lemma), -pi as pi. */
static inline double km_wrap(double x) {
    if (x > -KM_IK_PI && x <= KM_IK_PI) return x;
    if (x > KM_IK_PI && x < 9.0) return x - KM_IK_TWO_PI;
    if (x <= -KM_IK_PI && x > -9.0) {
        x += KM_IK_TWO_PI;
        return x <= -KM_IK_PI ? KM_IK_PI : x;
    }
    const double r = remainder(x, KM_IK_TWO_PI);
    return r <= -KM_IK_PI ? KM_IK_PI : r;
}

/* 0 when T (row-major 4x4) is a rigid transform, else -1 with ValueError set. */
static int km_ik_check(const double *T) {
    for (int i = 0; i < 16; i++)
        if (!isfinite(T[i])) {
            PyErr_SetString(PyExc_ValueError, "T holds NaN or infinite values");
            return -1;
        }
    double off = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            const double d = T[i] * T[j] + T[4 + i] * T[4 + j] + T[8 + i] * T[8 + j];
            const double e = fabs(d - (i == j));
            off = e > off ? e : off;
        }
    const double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                       T[2] * (T[4] * T[9] - T[5] * T[8]);
    /* a held joint in the middle: its cosine and sine in T[12], T[13] (_ik_prepare) */
    if (off > 1e-6 || det <= 0.0 || (!KM_IK_PIVOT && (T[12] != 0.0 || T[13] != 0.0)) ||
        T[14] != 0.0 || T[15] != 1.0) {
        PyErr_SetString(PyExc_ValueError,
                        "T is not a pose: its upper-left 3x3 must be a rotation (orthonormal, "
                        "det +1) and its last row 0 0 0 1");
        return -1;
    }
    return 0;
}

/* The checked candidate q (solver order, wrapped and placed in the limits by the
   solver, which prints those steps with the chain's references and limits folded in:
   emit/ik.py), into out[count] when it is new (distinct: it
   differs from every other by construction, not tested); the new count. */
static inline int km_ik_put(const double *q, double (*out)[KM_IK_N], int count, int distinct) {
    for (int o = distinct ? count : 0; o < count; o++) {
        int k = 0;
        while (k < KM_IK_N && fabs(q[k] - out[o][k]) <= 1e-9) k++;
        if (k == KM_IK_N) return count; /* a duplicate */
    }
    if (count < KM_IK_MAX) memcpy(out[count++], q, KM_IK_N * sizeof(double));
    return count;
}

/* The class's solver (printed by each extension after this text): every solution of the
   pose T (row-major 4x4) with hints (q_near - references) into out, their count. */
static int km_ik_solve(const double *T, const double *hint, int limits, double (*out)[KM_IK_N]);

/* Every solution of the checked pose T into out (at most KM_IK_MAX): their count. */
static int km_ik_one(const double *T, const double *near, int limits, double (*out)[KM_IK_N]) {
    double hint[KM_IK_N] = {0};
    if (near != NULL)
        for (int k = 0; k < KM_IK_N; k++) hint[k] = near[k] - KM_IK_REF[k];
    const int count = km_ik_solve(T, hint, limits, out);
    if (near != NULL) { /* stable insertion sort by squared distance to near */
        double key[KM_IK_MAX];
        for (int o = 0; o < count; o++) {
            key[o] = 0.0;
            for (int k = 0; k < KM_IK_N; k++) key[o] += (out[o][k] - near[k]) * (out[o][k] - near[k]);
        }
        for (int i = 1; i < count; i++)
            for (int j = i; j > 0 && key[j - 1] > key[j]; j--) {
                double row[KM_IK_N], kk = key[j];
                memcpy(row, out[j], sizeof row);
                memcpy(out[j], out[j - 1], sizeof row);
                memcpy(out[j - 1], row, sizeof row);
                key[j] = key[j - 1], key[j - 1] = kk;
            }
    }
    return count;
}

/* Poses [start, stop) of a checked batch t into s (NaN-padded rows of KM_IK_MAX) and c;
   near NULL, one row for all (each = 0) or one per pose. Touches no Python object: a
   thread may run a block of rows. */
static void km_ik_rows(const double *t, const double *near, int each, int limits,
                       npy_intp start, npy_intp stop, double *s, npy_intp *c) {
    for (npy_intp i = start; i < stop; i++) {
        double (*rows)[KM_IK_N] = (double (*)[KM_IK_N])(s + i * KM_IK_MAX * KM_IK_N);
        const int count = km_ik_one(t + 16 * i, near == NULL ? NULL : near + (each ? i * KM_IK_N : 0),
                                    limits, rows);
        for (int k = count * KM_IK_N; k < KM_IK_MAX * KM_IK_N; k++)
            s[i * KM_IK_MAX * KM_IK_N + k] = NAN;
        c[i] = count;
    }
}

/* A C-contiguous native float64 ndarray with `nd` dimensions ending in the `tail` sizes. */
static int km_ik_fits(PyObject *obj, int nd, const npy_intp *tail, int ntail) {
    if (!PyArray_CheckExact(obj)) return 0;
    PyArrayObject *a = (PyArrayObject *)obj;
    if (PyArray_NDIM(a) != nd || PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_ISNOTSWAPPED(a) ||
        !PyArray_CHKFLAGS(a, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED))
        return 0;
    for (int i = 0; i < ntail; i++)
        if (PyArray_DIM(a, nd - ntail + i) != tail[i]) return 0;
    return 1;
}

static PyObject *km_ik_refuse(int strict, const char *message) {
    if (!strict) Py_RETURN_NONE;
    PyErr_SetString(PyExc_ValueError, message);
    return NULL;
}

static PyObject *py_ik(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    static const npy_intp pose[2] = {4, 4}, joints[1] = {KM_IK_N};
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "ik() takes 4 arguments");
        return NULL;
    }
    const int limits = PyObject_IsTrue(args[2]), strict = PyObject_IsTrue(args[3]);
    if (limits < 0 || strict < 0) return NULL;
    PyObject *T = args[0], *near = args[1];
    const int batch = km_ik_fits(T, 3, pose, 2);
    if (!batch && !km_ik_fits(T, 2, pose, 2))
        return km_ik_refuse(strict, "T must be a 4x4 pose or an (N, 4, 4) batch");
    const npy_intp n = batch ? PyArray_DIM((PyArrayObject *)T, 0) : 1;
    int each = 0;
    if (near != Py_None) {
        each = batch && km_ik_fits(near, 2, joints, 1) && PyArray_DIM((PyArrayObject *)near, 0) == n;
        if (!each && !km_ik_fits(near, 1, joints, 1))
            return km_ik_refuse(strict, "q_near must hold one finite value per solved joint, per pose");
        const double *v = PyArray_DATA((PyArrayObject *)near);
        for (npy_intp i = 0; i < (each ? n : 1) * KM_IK_N; i++)
            if (!isfinite(v[i])) return km_ik_refuse(1, "q_near must hold finite joint values");
    }
    const double *t = PyArray_DATA((PyArrayObject *)T);
    const double *q = near == Py_None ? NULL : PyArray_DATA((PyArrayObject *)near);
    double out[KM_IK_MAX][KM_IK_N];
    if (!batch) {
        if (km_ik_check(t) < 0) return NULL;
        const int count = km_ik_one(t, q, limits, out);
        npy_intp dims[2] = {count, KM_IK_N};
        PyObject *result = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
        if (result != NULL && count)
            memcpy(PyArray_DATA((PyArrayObject *)result), out, (size_t)count * sizeof out[0]);
        return result;
    }
    for (npy_intp i = 0; i < n; i++)
        if (km_ik_check(t + 16 * i) < 0) return NULL;
    npy_intp dims[3] = {n, KM_IK_MAX, KM_IK_N};
    PyObject *solutions = PyArray_SimpleNew(3, dims, NPY_DOUBLE);
    PyObject *counts = PyArray_SimpleNew(1, dims, NPY_INTP);
    if (solutions == NULL || counts == NULL) {
        Py_XDECREF(solutions);
        Py_XDECREF(counts);
        return NULL;
    }
    double *s = PyArray_DATA((PyArrayObject *)solutions);
    npy_intp *c = PyArray_DATA((PyArrayObject *)counts);
    Py_BEGIN_ALLOW_THREADS;
    km_ik_rows(t, q, each, limits, 0, n, s, c);
    Py_END_ALLOW_THREADS;
    PyObject *pair = PyTuple_Pack(2, solutions, counts);
    Py_DECREF(solutions);
    Py_DECREF(counts);
    return pair;
}

#ifdef KM_IK_DIRECT
/* The module's public `ik(T, q_near=None, limits=True)` of a chain solved as it is (no
   held joints, not reversed): T, q_near and limits by position or name, in the fast form
   of py_ik; anything else (and a wrong keyword) goes to the wrapper's `ik` (bound by
   `_bind`), which converts and calls `_ik` strictly, with the Python module's errors. */
static PyObject *py_ik_direct(PyObject *self, PyObject *const *args, Py_ssize_t nargs,
                              PyObject *kwnames) {
    static const char *const names[3] = {"T", "q_near", "limits"};
    PyObject *pass[4] = {NULL, Py_None, Py_True, Py_False};
    int fast = nargs <= 3, given[3] = {0, 0, 0};
    for (Py_ssize_t i = 0; fast && i < nargs; i++) pass[i] = args[i], given[i] = 1;
    const Py_ssize_t nkw = kwnames == NULL ? 0 : PyTuple_Size(kwnames);
    for (Py_ssize_t k = 0; fast && k < nkw; k++) {
        PyObject *key = PyTuple_GetItem(kwnames, k);
        int j = 0;
        while (j < 3 && PyUnicode_CompareWithASCIIString(key, names[j]) != 0) j++;
        if (j == 3 || given[j])
            fast = 0;
        else
            pass[j] = args[nargs + k], given[j] = 1;
    }
    if (fast && given[0]) {
        PyObject *result = py_ik(self, pass, 4);
        if (result != Py_None) return result; /* the solutions, or an error */
        Py_DECREF(result);
    }
    return km_call_fallback(self, "ik", args, nargs, kwnames);
}
#endif

/* == section solver: not pasted, each extension prints its own after the runtime == */
static int km_ik_solve(const double *T, const double *hint, int limits, double (*out)[KM_IK_N]) {
    const double t[KM_IK_N] = {hint[0]};
    (void)limits;
    return T[0] > 0.0 ? km_ik_put(t, out, 0, 0) : 0;
}
