/* Runtime of every compiled model extension, in named sections (emit/runtime: c_helper).

   A generated extension defines, for each public function, a kernel (straight-line C
   over one configuration) and a km_function describing it, then calls km_call (one
   configuration), km_pose (the seed's pose function) or km_batch (N configurations)
   from METH_FASTCALL entry points. The Python wrapper module has already checked the
   arguments (and raised the Python module's errors) or is about to; these functions
   only read memory and write results, through NumPy's C API:

   - one configuration: each per-configuration argument must be an ndarray (exactly,
     no subclass) of float64 in native byte order, of shape (KM_SIZE(k),): KM_NQ for the
     configuration (the first), KM_NV for velocities, accelerations and torques (both
     KM_NJ for a fixed base), C-contiguous (its numbers are copied out, so it need not be
     aligned), the payload mass a float
     or int (None too for the seed's gravity function, the Python module's "no
     payload") and the centre of mass a tuple or list of 3 floats or ints; a payload
     mass of 0 runs the payload-free kernel (the centre of mass is not read). Then each
     output is a new C-contiguous, writable float64 array, returned alone or as a
     tuple: the outputs of one call are views, one after the other, into one new block
     (a small object of this runtime, never resized), as the Python module's are into
     one bytearray (an array that owns its data costs more to make and free), written
     through PyArray_DATA. Anything else returns None, and the wrapper checks and
     converts the arguments as the Python module does (its errors, its order) and
     calls again: the common call costs no Python-level check.
   - the seed's pose function, km_pose(q, tcp, out): with q in the form above, no tool
     (tcp None) and out one of "pR", "T", "x", "p", "R" (an exact str), the whole
     result: (p, R, J), (T, J), (x, J) with x the position and the unit quaternion
     (w, x, y, z), w >= 0, computed as the wrapper's _quaternion does (the same
     operations in the same order, so the same numbers), (p, J) or (R, J). Anything
     else returns None (the wrapper applies the tool and `out` itself, and raises).
   - a batch: arrays of shape (N, KM_SIZE(k)), used as they are when C-contiguous, aligned,
     native float64 ndarrays, else converted (PyArray_FROMANY); each output is a new
     C-contiguous (N, ...) array that owns its data (PyArray_SimpleNew); a payload mass
     of 0 runs the payload-free kernel, as one configuration does, so a batch equals
     its rows. The loop runs with the GIL released, split into contiguous ranges over
     HATCH_KINMODELS_THREADS threads (unset or 1: the calling thread only; an integer
     k: at most k threads; "auto": one per online CPU; a thread gets at least
     KM_MIN_CHUNK configurations). Every configuration is computed alone, so results
     do not depend on the number of threads. A function with a wide kernel (km_wide)
     runs KM_LANES configurations per call of it, the rest one at a time: each lane the
     same operations as the kernel, so a batch still equals its rows bit for bit.

   Compiled against NumPy >= 2's headers (an extension built with NumPy 1's does not
   import on NumPy 2; one built with NumPy 2's runs on NumPy >= the NPY_TARGET_VERSION
   the build defines), with NPY_NO_DEPRECATED_API; the C API is imported in the
   module's exec slot. On Python >= 3.11 the build defines Py_LIMITED_API (the stable
   ABI, which NumPy's headers support). */

/* == section includes: the extension's first lines == */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <numpy/arrayobject.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifndef _WIN32
#include <pthread.h>
#include <unistd.h>
#endif

/* == section stand-ins: not pasted, each extension defines its own == */
#define KM_NJ 1
#define KM_NQ 1
#define KM_NV 1
#define KM_POSE /* as an extension with the seed's pose function does */

/* == section runtime: pasted after the extension's KM_NJ == */

#define KM_SIZE(k) ((k) == 0 ? KM_NQ : KM_NV) /* numbers of per-configuration argument k */
#define KM_NMAX (KM_NQ > KM_NV ? KM_NQ : KM_NV)

#define KM_MAX_ARRAYS 4
#define KM_MAX_SHARED 4
#define KM_MAX_OUTPUTS 4
#define KM_MAX_DIMS 8 /* of an output, the batch axis included */
#define KM_MIN_CHUNK 1024
#define KM_MAX_THREADS 256
#define KM_THREADS_ENV "HATCH_KINMODELS_THREADS"

typedef void (*km_kernel)(const double *const *a, const double *s, double *const *o);
/* A wide kernel: KM_LANES configurations at once, one in each lane of a vector of doubles
   (GCC's and clang's vector extension): a[l][k] / o[l][k] are the arrays and outputs of
   lane l. Each lane runs the same operations as the kernel (no fused multiply-add, libm
   for cos, sin, ... lane by lane), so the same numbers as KM_LANES kernel calls. On x86
   four lanes in AVX, compiled for it alone (target attribute, no -march) and run only
   where the CPU has it (KM_HAVE_WIDE, at run time); elsewhere two lanes (NEON on arm64).
   On x86 such a function also has a fast kernel: the kernel's own statements compiled for
   AVX (VEX encoding: three operands, so about half the register copies of SSE2's, and no
   merging scalar moves), which one configuration and a batch's rest run where the CPU
   has AVX; KM_X86_ONLY(x) is x on x86, NULL elsewhere. */
#if defined(__x86_64__) || defined(__i386__)
#define KM_X86 1
#define KM_X86_ONLY(x) x
#define KM_LANES 4
#define KM_WIDE __attribute__((target("avx")))
#define KM_HAVE_WIDE() __builtin_cpu_supports("avx")
#define KM_SPLAT(x) {x, x, x, x}
#define KM_LOAD(a, k, i) {a[0][k][i], a[1][k][i], a[2][k][i], a[3][k][i]}
#define KM_STORE(o, k, i, e) \
    (o[0][k][i] = (e)[0], o[1][k][i] = (e)[1], o[2][k][i] = (e)[2], o[3][k][i] = (e)[3])
#else
#define KM_X86_ONLY(x) NULL
#define KM_LANES 2
#define KM_WIDE
#define KM_HAVE_WIDE() 1
#define KM_SPLAT(x) {x, x}
#define KM_LOAD(a, k, i) {a[0][k][i], a[1][k][i]}
#define KM_STORE(o, k, i, e) (o[0][k][i] = (e)[0], o[1][k][i] = (e)[1])
#endif

typedef double km_v __attribute__((vector_size(8 * KM_LANES)));
typedef void (*km_wide)(const double *(*a)[KM_MAX_ARRAYS], const double *s,
                        double *(*o)[KM_MAX_OUTPUTS]);

#define KM_LANEWISE(name, call)                       \
    KM_WIDE static inline km_v kmv_##name(km_v x) {   \
        km_v r = x;                                   \
        for (int l = 0; l < KM_LANES; l++) r[l] = call; \
        return r;                                     \
    }
KM_LANEWISE(cos, cos(x[l]))
KM_LANEWISE(sin, sin(x[l]))
KM_LANEWISE(sqrt, sqrt(x[l]))
KM_WIDE static inline km_v kmv_atan2(km_v y, km_v x) {
    km_v r = x;
    for (int l = 0; l < KM_LANES; l++) r[l] = atan2(y[l], x[l]);
    return r;
}
KM_WIDE static inline km_v kmv_pow(km_v x, double e) {
    km_v r = x;
    for (int l = 0; l < KM_LANES; l++) r[l] = pow(x[l], e);
    return r;
}

typedef struct km_function {
    const char *name;
    km_kernel kernel;
    int arrays;             /* per-configuration arguments, KM_SIZE(k) numbers each */
    int shared;             /* shared numbers after the arrays: 0, or 4 (mass, com) */
    int outputs;            /* outputs, each `sizes[k]` numbers per configuration */
    const npy_intp *sizes;
    const struct km_function *zero; /* the payload-free variant, run when the mass is 0 */
    const npy_intp *dims;   /* per output: its number of dimensions, then its shape */
    int none_is_zero;       /* a mass of None is no payload (the seed's gravity function) */
    km_wide wide;           /* NULL, or the wide kernel a batch runs, KM_LANES at a time */
    km_kernel fast;         /* NULL, or the kernel compiled for AVX (x86), run where it can */
} km_function;

/* The kernel that computes one configuration of `f` here: its fast one where it can run. */
static km_kernel km_one(const km_function *f) {
    return f->fast != NULL && KM_HAVE_WIDE() ? f->fast : f->kernel;
}

/* The memory of the arrays one call returns, their base: ob_size doubles after a header
   of KM_BLOCK_HEAD bytes (a multiple of 16, as PyObject_Malloc's alignment is), never
   resized (a bytearray could be, under the arrays). */
#define KM_BLOCK_HEAD ((int)((sizeof(PyVarObject) + 15) / 16 * 16))

static PyTypeObject *km_block = NULL;

static void km_block_dealloc(PyObject *self) {
    PyTypeObject *type = Py_TYPE(self);
    PyObject_Free(self); /* made by PyObject_Malloc (km_views) */
    Py_DECREF(type);
}

static PyType_Slot km_block_slots[] = {
    {Py_tp_dealloc, (void *)km_block_dealloc},
    {Py_tp_free, (void *)PyObject_Free},
    {Py_tp_doc, (void *)"The memory of the arrays one call of a compiled model returned."},
    {0, NULL},
};

static PyType_Spec km_block_spec = {
    "_kinmodels.block", KM_BLOCK_HEAD, sizeof(double),
    Py_TPFLAGS_DEFAULT | Py_TPFLAGS_DISALLOW_INSTANTIATION, km_block_slots,
};

static int km_exec(PyObject *module) {
    (void)module;
    if (PyArray_ImportNumPyAPI() < 0) return -1; /* once per process */
    if (km_block == NULL) km_block = (PyTypeObject *)PyType_FromSpec(&km_block_spec);
    return km_block == NULL ? -1 : 0;
}

/* A new float64 array of shape (n, *shape) for the output dims `d` (a batch's output). */
static PyObject *km_new(const npy_intp *d, npy_intp n) {
    npy_intp shape[KM_MAX_DIMS];
    int nd = 0;
    shape[nd++] = n;
    for (npy_intp j = 0; j < d[0]; j++) shape[nd++] = d[1 + j];
    return PyArray_SimpleNew(nd, shape, NPY_DOUBLE);
}

static double *km_data(PyObject *array) {
    return (double *)PyArray_DATA((PyArrayObject *)array);
}

/* A tuple of `count` new references (stolen, also on error). */
static PyObject *km_tuple(PyObject *const *items, int count) {
    PyObject *tuple = PyTuple_New(count);
    for (int k = 0; k < count; k++) {
        if (tuple == NULL)
            Py_DECREF(items[k]);
        else
            PyTuple_SetItem(tuple, k, items[k]);
    }
    return tuple;
}

/* New float64 arrays of the shapes dims[k] (each: its number of dimensions, then its
   shape) into arrays[k], o[k] their data: C-contiguous, writable views, one after the
   other, into one new block (as the Python module's outputs are views into one
   bytearray; cheaper than arrays that own their data). -1 on error (nothing held). */
static int km_views(const npy_intp *const *dims, int count, PyObject **arrays, double **o) {
    npy_intp sizes[KM_MAX_OUTPUTS], total = 0;
    for (int k = 0; k < count; k++) {
        sizes[k] = 1;
        for (npy_intp j = 0; j < dims[k][0]; j++) sizes[k] *= dims[k][1 + j];
        total += sizes[k];
    }
    /* not PyType_GenericAlloc, which zeroes the numbers (all of them get written) */
    size_t bytes = (size_t)KM_BLOCK_HEAD + (size_t)total * sizeof(double);
    PyObject *buffer = (PyObject *)PyObject_Malloc(bytes);
    if (buffer == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    PyObject_InitVar((PyVarObject *)buffer, km_block, total); /* holds a reference to km_block */
    double *data = (double *)((char *)buffer + KM_BLOCK_HEAD);
    int made = 0;
    for (; made < count; made++) {
        PyArray_Descr *f8 = PyArray_DescrFromType(NPY_DOUBLE); /* stolen by the array */
        arrays[made] = f8 == NULL ? NULL
                                  : PyArray_NewFromDescr(&PyArray_Type, f8, (int)dims[made][0],
                                                         (npy_intp *)dims[made] + 1, NULL, data,
                                                         NPY_ARRAY_CARRAY, NULL);
        if (arrays[made] == NULL) break;
        Py_INCREF(buffer); /* stolen by the array, also on error */
        if (PyArray_SetBaseObject((PyArrayObject *)arrays[made], buffer) < 0) {
            Py_DECREF(arrays[made]);
            break;
        }
        o[made] = data;
        data += sizes[made];
    }
    Py_DECREF(buffer);
    if (made == count) return 0;
    while (made > 0) Py_DECREF(arrays[--made]);
    return -1;
}

/* The outputs of f (n < 0: one configuration, as views; else each a new (n, ...) array),
   o[k] their data; the result alone or as a tuple. NULL on error (nothing held). */
static PyObject *km_outputs(const km_function *f, npy_intp n, double **o) {
    PyObject *arrays[KM_MAX_OUTPUTS];
    const npy_intp *dims[KM_MAX_OUTPUTS];
    const npy_intp *d = f->dims;
    for (int k = 0; k < f->outputs; k++, d += 1 + d[0]) dims[k] = d;
    if (n < 0) {
        if (km_views(dims, f->outputs, arrays, o) < 0) return NULL;
    } else {
        for (int k = 0; k < f->outputs; k++) {
            arrays[k] = km_new(dims[k], n);
            if (arrays[k] == NULL) {
                while (k > 0) Py_DECREF(arrays[--k]);
                return NULL;
            }
            o[k] = km_data(arrays[k]);
        }
    }
    return f->outputs == 1 ? arrays[0] : km_tuple(arrays, f->outputs);
}

static int km_arity(const km_function *f, const char *suffix, Py_ssize_t nargs,
                    Py_ssize_t want) {
    if (nargs == want) return 0;
    PyErr_Format(PyExc_TypeError, "%s%s() takes %zd arguments (%zd given)", f->name, suffix,
                 want, nargs);
    return -1;
}

/* An ndarray (exactly) of native float64 with `nd` dimensions, the last `size` (and the
   first n when nd is 2 and n >= 0), C-contiguous, and aligned when `aligned`. */
static int km_fits(PyObject *obj, int nd, npy_intp n, int aligned, npy_intp size) {
    if (!PyArray_CheckExact(obj)) return 0;
    PyArrayObject *a = (PyArrayObject *)obj;
    int flags = NPY_ARRAY_C_CONTIGUOUS | (aligned ? NPY_ARRAY_ALIGNED : 0);
    return PyArray_NDIM(a) == nd && PyArray_DIM(a, nd - 1) == size &&
           (nd == 1 || n < 0 || PyArray_DIM(a, 0) == n) && PyArray_TYPE(a) == NPY_DOUBLE &&
           PyArray_CHKFLAGS(a, flags) && PyArray_ISNOTSWAPPED(a);
}

/* `size` numbers of `obj` into `dst` when it is one configuration in the fast form: 1,
   else 0. */
static int km_vector(PyObject *obj, double *dst, npy_intp size) {
    if (!km_fits(obj, 1, -1, 0, size)) return 0;
    memcpy(dst, PyArray_DATA((PyArrayObject *)obj), (size_t)size * sizeof(double));
    return 1;
}

/* A float or int as a double into `dst`: 1, else 0 (no error set). */
static int km_number(PyObject *obj, double *dst) {
    if (!PyFloat_Check(obj) && !PyLong_Check(obj)) return 0;
    *dst = PyFloat_AsDouble(obj);
    if (*dst == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        return 0;
    }
    return 1;
}

/* A tuple or list of 3 floats or ints into `dst`: 1, else 0 (no error set). */
static int km_point(PyObject *obj, double *dst) {
    int tuple = PyTuple_Check(obj);
    if (!tuple && !PyList_Check(obj)) return 0;
    if ((tuple ? PyTuple_Size(obj) : PyList_Size(obj)) != 3) return 0;
    for (Py_ssize_t i = 0; i < 3; i++) {
        PyObject *item = tuple ? PyTuple_GetItem(obj, i) : PyList_GetItem(obj, i);
        if (item == NULL || !km_number(item, dst + i)) return 0;
    }
    return 1;
}

static int km_shared(const km_function *f, PyObject *const *args, double *s) {
    for (int k = 0; k < f->shared; k++) {
        s[k] = PyFloat_AsDouble(args[f->arrays + k]);
        if (s[k] == -1.0 && PyErr_Occurred()) return -1;
    }
    return 0;
}

/* One configuration: the outputs, or None when an argument is not in the form above (the
   wrapper then checks and converts it). Arguments: the arrays, then (payload functions)
   the mass and the centre of mass. */
static PyObject *km_call(const km_function *f, PyObject *const *args, Py_ssize_t nargs) {
    double in[KM_MAX_ARRAYS][KM_NMAX];
    const double *a[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED] = {0.0, 0.0, 0.0, 0.0};
    double *o[KM_MAX_OUTPUTS];
    if (km_arity(f, "", nargs, f->arrays + (f->shared ? 2 : 0)) < 0) return NULL;
    for (int k = 0; k < f->arrays; k++) {
        if (!km_vector(args[k], in[k], KM_SIZE(k))) Py_RETURN_NONE;
        a[k] = in[k];
    }
    if (f->shared) {
        PyObject *mass = args[f->arrays];
        if (f->none_is_zero && mass == Py_None)
            s[0] = 0.0;
        else if (!km_number(mass, &s[0]))
            Py_RETURN_NONE;
        if (f->zero != NULL && s[0] == 0.0)
            f = f->zero; /* no payload: the centre of mass is not read */
        else if (!km_point(args[f->arrays + 1], &s[1]))
            Py_RETURN_NONE;
    }
    PyObject *out = km_outputs(f, -1, o);
    if (out == NULL) return NULL;
    km_one(f)(a, s, o);
    return out;
}

#ifdef KM_POSE /* defined by an extension with the seed's pose function */

/* The wrapper's _quaternion(R) (R row-major) into wxyz: the same operations in the same
   order. 0 when Python's math.sqrt would raise (a negative argument): the wrapper
   computes it then. */
static int km_quaternion(const double *R, double *wxyz) {
    const double r00 = R[0], r01 = R[1], r02 = R[2];
    const double r10 = R[3], r11 = R[4], r12 = R[5];
    const double r20 = R[6], r21 = R[7], r22 = R[8];
    const double tr = r00 + r11 + r22;
    double t, s, w, x, y, z;
    if (tr > 0.0) {
        t = tr + 1.0;
    } else if (r00 > r11 && r00 > r22) {
        t = 1.0 + r00 - r11 - r22;
    } else if (r11 > r22) {
        t = 1.0 + r11 - r00 - r22;
    } else {
        t = 1.0 + r22 - r00 - r11;
    }
    if (t < 0.0) return 0;
    s = 2.0 * sqrt(t);
    if (tr > 0.0) {
        w = 0.25 * s, x = (r21 - r12) / s, y = (r02 - r20) / s, z = (r10 - r01) / s;
    } else if (r00 > r11 && r00 > r22) {
        w = (r21 - r12) / s, x = 0.25 * s, y = (r01 + r10) / s, z = (r02 + r20) / s;
    } else if (r11 > r22) {
        w = (r02 - r20) / s, x = (r01 + r10) / s, y = 0.25 * s, z = (r12 + r21) / s;
    } else {
        w = (r10 - r01) / s, x = (r02 + r20) / s, y = (r12 + r21) / s, z = 0.25 * s;
    }
    if (w < 0.0) w = -w, x = -x, y = -y, z = -z;
    wxyz[0] = w, wxyz[1] = x, wxyz[2] = y, wxyz[3] = z;
    return 1;
}

/* The seed's pose function (outputs p (3,), R (3, 3), J) with its `tcp` and `out`: the
   result when tcp is None and out is one of "pR", "T", "x", "p", "R", else None. */
static PyObject *km_pose(const km_function *f, PyObject *const *args, Py_ssize_t nargs) {
    double q[KM_NQ], p[3], R[9], s[KM_MAX_SHARED] = {0.0, 0.0, 0.0, 0.0};
    const double *a[1] = {q};
    double *o[3] = {p, R, NULL}, *data[3];
    PyObject *items[3];
    Py_ssize_t len = 0;
    if (km_arity(f, "", nargs, 3) < 0) return NULL;
    if (!km_vector(args[0], q, KM_NQ) || args[1] != Py_None || !PyUnicode_CheckExact(args[2]))
        Py_RETURN_NONE;
    const char *out = PyUnicode_AsUTF8AndSize(args[2], &len);
    if (out == NULL) {
        PyErr_Clear();
        Py_RETURN_NONE;
    }
    char kind = len == 2 && memcmp(out, "pR", 2) == 0 ? 'B' : len == 1 ? out[0] : '\0';
    if (kind != 'B' && kind != 'T' && kind != 'x' && kind != 'p' && kind != 'R')
        Py_RETURN_NONE; /* the wrapper raises the Python module's error */
    const npy_intp *dp = f->dims, *dR = dp + 1 + dp[0], *dJ = dR + 1 + dR[0];
    static const npy_intp four[3] = {2, 4, 4}, seven[2] = {1, 7};
    const npy_intp *dims[3] = {kind == 'T' ? four : kind == 'x' ? seven : kind == 'R' ? dR : dp,
                               kind == 'B' ? dR : dJ, dJ};
    int n = kind == 'B' ? 3 : 2;
    if (km_views(dims, n, items, data) < 0) return NULL;
    if (kind == 'B' || kind == 'p') o[0] = data[0];
    if (kind == 'B') o[1] = data[1];
    if (kind == 'R') o[1] = data[0];
    o[2] = data[n - 1];
    f->kernel(a, s, o);
    double *d = data[0];
    if (kind == 'x') {
        memcpy(d, p, sizeof p);
        if (!km_quaternion(R, d + 3)) {
            for (int k = 0; k < n; k++) Py_DECREF(items[k]);
            Py_RETURN_NONE;
        }
    } else if (kind == 'T') { /* [[R, p], [0, 0, 0, 1]], as numpy.eye(4) filled in */
        for (int i = 0; i < 3; i++) {
            memcpy(d + 4 * i, R + 3 * i, 3 * sizeof(double));
            d[4 * i + 3] = p[i];
        }
        d[12] = d[13] = d[14] = 0.0;
        d[15] = 1.0;
    }
    return km_tuple(items, n);
}

#endif /* KM_POSE */

typedef struct {
    const km_function *f;
    Py_ssize_t start, stop;
    const double *a[KM_MAX_ARRAYS];
    const double *s;
    double *o[KM_MAX_OUTPUTS];
} km_range;

static void km_run(const km_range *r) {
    const km_function *f = r->f;
    const double *a[KM_LANES][KM_MAX_ARRAYS];
    double *o[KM_LANES][KM_MAX_OUTPUTS];
    Py_ssize_t i = r->start;
    if (f->wide != NULL && KM_HAVE_WIDE()) {
        for (; i + KM_LANES <= r->stop; i += KM_LANES) {
            for (int l = 0; l < KM_LANES; l++) {
                for (int k = 0; k < f->arrays; k++) a[l][k] = r->a[k] + (i + l) * KM_SIZE(k);
                for (int k = 0; k < f->outputs; k++) o[l][k] = r->o[k] + (i + l) * f->sizes[k];
            }
            f->wide(a, r->s, o);
        }
    }
    km_kernel one = km_one(f);
    for (; i < r->stop; i++) { /* the rest (all without a wide kernel): one at a time */
        for (int k = 0; k < f->arrays; k++) a[0][k] = r->a[k] + i * KM_SIZE(k);
        for (int k = 0; k < f->outputs; k++) o[0][k] = r->o[k] + i * f->sizes[k];
        one(a[0], r->s, o[0]);
    }
}

/* The number of threads HATCH_KINMODELS_THREADS asks for (1 when unset); -1: invalid. */
static long km_threads_wanted(void) {
    const char *env = getenv(KM_THREADS_ENV);
    if (env == NULL || env[0] == '\0') return 1;
    if (strcmp(env, "auto") == 0) {
#ifdef _WIN32
        return 1;
#else
        long cpus = sysconf(_SC_NPROCESSORS_ONLN);
        return cpus > 0 ? cpus : 1;
#endif
    }
    char *end = NULL;
    long k = strtol(env, &end, 10);
    if (end == env || *end != '\0' || k < 1) return -1;
    return k;
}

#ifndef _WIN32
static void *km_thread(void *arg) {
    km_run((const km_range *)arg);
    return NULL;
}
#endif

/* Configurations [0, n) in `threads` contiguous ranges (the caller runs the first). */
static void km_split(const km_range *all, Py_ssize_t n, long threads) {
#ifdef _WIN32
    (void)n;
    (void)threads;
    km_run(all);
#else
    km_range ranges[KM_MAX_THREADS];
    pthread_t ids[KM_MAX_THREADS];
    int started[KM_MAX_THREADS];
    for (long t = 0; t < threads; t++) {
        ranges[t] = *all;
        ranges[t].start = n * t / threads;
        ranges[t].stop = n * (t + 1) / threads;
        started[t] = t > 0 && pthread_create(&ids[t], NULL, km_thread, &ranges[t]) == 0;
    }
    km_run(&ranges[0]);
    for (long t = 1; t < threads; t++) {
        if (started[t])
            pthread_join(ids[t], NULL);
        else
            km_run(&ranges[t]); /* no thread could be started: run it here */
    }
#endif
}

/* `obj` as a C-contiguous, aligned float64 array of shape (N, size) (a new reference: `obj`
   itself when it is one, else a converted copy), N the first array's; NULL on error. */
static PyObject *km_batch_array(PyObject *obj, npy_intp *n, npy_intp size) {
    PyObject *array;
    if (km_fits(obj, 2, *n, 1, size)) {
        Py_INCREF(obj);
        array = obj;
    } else {
        array = PyArray_FROMANY(obj, NPY_DOUBLE, 2, 2, NPY_ARRAY_IN_ARRAY | NPY_ARRAY_ENSUREARRAY);
        if (array == NULL) return NULL;
        if (!km_fits(array, 2, *n, 1, size)) {
            Py_DECREF(array);
            PyErr_Format(PyExc_ValueError, "expected float64 arrays of shape (N, %d)",
                         (int)size);
            return NULL;
        }
    }
    *n = PyArray_DIM((PyArrayObject *)array, 0);
    return array;
}

/* N configurations: each output for all N, a C-contiguous (N, ...) array. */
static PyObject *km_batch(const km_function *f, PyObject *const *args, Py_ssize_t nargs) {
    PyObject *inputs[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED];
    km_range all;
    npy_intp n = -1;
    int held = 0;
    PyObject *out = NULL;
    if (km_arity(f, "_batch", nargs, f->arrays + f->shared) < 0) return NULL;
    long threads = km_threads_wanted();
    if (threads < 0) {
        PyErr_Format(PyExc_ValueError, "%s must be a positive integer or 'auto', got '%s'",
                     KM_THREADS_ENV, getenv(KM_THREADS_ENV));
        return NULL;
    }
    for (; held < f->arrays; held++) {
        inputs[held] = km_batch_array(args[held], &n, KM_SIZE(held));
        if (inputs[held] == NULL) goto done;
        all.a[held] = km_data(inputs[held]);
    }
    if (km_shared(f, args, s) < 0) goto done;
    if (f->zero != NULL && s[0] == 0.0) f = f->zero; /* as one configuration does */
    out = km_outputs(f, n, all.o);
    if (out == NULL) goto done;
    all.f = f;
    all.s = s;
    all.start = 0;
    all.stop = n;
    if (threads > n / KM_MIN_CHUNK) threads = n / KM_MIN_CHUNK;
    if (threads > KM_MAX_THREADS) threads = KM_MAX_THREADS;
    if (threads < 1) threads = 1;
    Py_BEGIN_ALLOW_THREADS
    if (threads == 1)
        km_run(&all);
    else
        km_split(&all, n, threads);
    Py_END_ALLOW_THREADS
done:
    while (held > 0) Py_DECREF(inputs[--held]);
    return out;
}
