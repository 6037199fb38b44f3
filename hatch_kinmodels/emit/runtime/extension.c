/* Runtime of every compiled model extension (pasted below the mark).

   A generated extension defines, for each public function, a kernel (straight-line C
   over one configuration) and a km_function describing it, then calls km_call (one
   configuration) or km_batch (N configurations) from METH_FASTCALL entry points. The
   Python wrapper module has already checked the arguments (and raised the Python
   module's errors); these functions only read memory and write results:

   - one configuration: each per-configuration argument must be a C-contiguous float64
     vector of KM_NJ numbers (read through the buffer protocol), the payload mass a
     float or int and the centre of mass a tuple or list of 3 floats or ints. Then each
     output is a new float64 numpy array (made by numpy.empty, called from here, and
     written through the buffer protocol), returned alone or as a tuple; a payload mass
     of 0 runs the payload-free kernel (the centre of mass is not read). Anything else returns None, and the wrapper checks and converts the
     arguments as the Python module does (its errors, its order) and calls again: the
     common call costs no Python-level check.
   - a batch: C-contiguous float64 arrays of shape (N, KM_NJ); each output is a new
     C-contiguous (N, ...) array; a payload mass of 0 runs the payload-free
     kernel, as one configuration does, so a batch equals its rows. The loop runs with the GIL released, split
     into contiguous ranges over HATCH_KINMODELS_THREADS threads (unset or 1: the
     calling thread only; an integer k: at most k threads; "auto": one per online
     CPU; a thread gets at least KM_MIN_CHUNK configurations). Every configuration
     is computed alone, so results do not depend on the number of threads.

   Only Python's own headers are needed (no numpy C API: numpy is used through its
   Python API only); on Python >= 3.11 the build defines Py_LIMITED_API (the buffer
   protocol is in the stable ABI from 3.11). */

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifndef _WIN32
#include <pthread.h>
#include <unistd.h>
#endif

#define KM_NJ 1 /* each generated extension defines its own (not pasted) */

/* -- pasted into generated extensions below this line -- */

#define KM_MAX_ARRAYS 4
#define KM_MAX_SHARED 4
#define KM_MAX_OUTPUTS 4
#define KM_MIN_CHUNK 1024
#define KM_MAX_THREADS 256
#define KM_THREADS_ENV "HATCH_KINMODELS_THREADS"

typedef void (*km_kernel)(const double *const *a, const double *s, double *const *o);

typedef struct km_function {
    const char *name;
    km_kernel kernel;
    int arrays;             /* per-configuration arguments, KM_NJ numbers each */
    int shared;             /* shared numbers after the arrays: 0, or 4 (mass, com) */
    int outputs;            /* outputs, each `sizes[k]` numbers per configuration */
    const Py_ssize_t *sizes;
    const struct km_function *zero; /* the payload-free variant, run when the mass is 0 */
    const Py_ssize_t *dims; /* per output: its number of dimensions, then its shape */
    PyObject **shapes;      /* per output: the argument tuple (shape,) of numpy.empty */
} km_function;

static PyObject *km_empty = NULL; /* numpy.empty */

static int km_exec(PyObject *module) {
    (void)module;
    if (km_empty != NULL) return 0;
    PyObject *numpy = PyImport_ImportModule("numpy");
    if (numpy == NULL) return -1;
    km_empty = PyObject_GetAttrString(numpy, "empty");
    Py_DECREF(numpy);
    return km_empty == NULL ? -1 : 0;
}

/* The argument tuple ((n, *shape),) of output k (n < 0: no leading axis, cached). */
static PyObject *km_shape(const km_function *f, int k, Py_ssize_t n) {
    const Py_ssize_t *d = f->dims;
    for (int j = 0; j < k; j++) d += 1 + d[0];
    if (n < 0 && f->shapes[k] != NULL) {
        Py_INCREF(f->shapes[k]);
        return f->shapes[k];
    }
    Py_ssize_t lead = n < 0 ? 0 : 1;
    PyObject *shape = PyTuple_New(lead + d[0]);
    if (shape == NULL) return NULL;
    for (Py_ssize_t j = 0; j < lead + d[0]; j++) {
        PyObject *v = PyLong_FromSsize_t(j < lead ? n : d[1 + j - lead]);
        if (v == NULL || PyTuple_SetItem(shape, j, v) < 0) {
            Py_DECREF(shape);
            return NULL;
        }
    }
    PyObject *args = PyTuple_Pack(1, shape);
    Py_DECREF(shape);
    if (args != NULL && n < 0) {
        Py_INCREF(args);
        f->shapes[k] = args;
    }
    return args;
}

/* New float64 arrays for the outputs (n < 0: one configuration), each written through
   views[k]; the result alone or as a tuple. NULL on error (nothing held). */
static PyObject *km_outputs(const km_function *f, Py_ssize_t n, Py_buffer *views, double **o) {
    PyObject *arrays[KM_MAX_OUTPUTS];
    int made = 0;
    for (; made < f->outputs; made++) {
        PyObject *args = km_shape(f, made, n);
        arrays[made] = args == NULL ? NULL : PyObject_Call(km_empty, args, NULL);
        Py_XDECREF(args);
        if (arrays[made] == NULL) break;
        if (PyObject_GetBuffer(arrays[made], &views[made], PyBUF_WRITABLE) < 0) {
            Py_DECREF(arrays[made]);
            break;
        }
        o[made] = (double *)views[made].buf;
    }
    PyObject *out = NULL;
    if (made == f->outputs) {
        if (made == 1) {
            out = arrays[0];
            Py_INCREF(out);
        } else {
            out = PyTuple_New(made);
            for (int k = 0; out != NULL && k < made; k++) {
                Py_INCREF(arrays[k]);
                PyTuple_SetItem(out, k, arrays[k]);
            }
        }
    }
    if (out == NULL) {
        while (made > 0) {
            made--;
            PyBuffer_Release(&views[made]);
            Py_DECREF(arrays[made]);
        }
        return NULL;
    }
    for (int k = 0; k < made; k++) Py_DECREF(arrays[k]); /* `out` holds them */
    return out;
}

static void km_release(const km_function *f, Py_buffer *views) {
    for (int k = 0; k < f->outputs; k++) PyBuffer_Release(&views[k]);
}

static int km_arity(const km_function *f, const char *suffix, Py_ssize_t nargs,
                    Py_ssize_t want) {
    if (nargs == want) return 0;
    PyErr_Format(PyExc_TypeError, "%s%s() takes %zd arguments (%zd given)", f->name, suffix,
                 want, nargs);
    return -1;
}

static int km_is_float64(const Py_buffer *view) {
    return view->itemsize == 8 && view->format != NULL &&
           (strcmp(view->format, "d") == 0 || strcmp(view->format, "=d") == 0);
}

/* KM_NJ numbers of `obj` into `dst` when it is a C-contiguous float64 vector: 1, else 0. */
static int km_vector(PyObject *obj, double *dst) {
    Py_buffer view;
    if (PyObject_GetBuffer(obj, &view, PyBUF_ND | PyBUF_FORMAT) < 0) {
        PyErr_Clear();
        return 0;
    }
    int fits = km_is_float64(&view) && view.ndim == 1 && view.shape[0] == KM_NJ;
    if (fits) memcpy(dst, view.buf, KM_NJ * sizeof(double));
    PyBuffer_Release(&view);
    return fits;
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
    double in[KM_MAX_ARRAYS][KM_NJ];
    const double *a[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED] = {0.0, 0.0, 0.0, 0.0};
    double *o[KM_MAX_OUTPUTS];
    Py_buffer views[KM_MAX_OUTPUTS];
    if (km_arity(f, "", nargs, f->arrays + (f->shared ? 2 : 0)) < 0) return NULL;
    for (int k = 0; k < f->arrays; k++) {
        if (!km_vector(args[k], in[k])) Py_RETURN_NONE;
        a[k] = in[k];
    }
    if (f->shared) {
        if (!km_number(args[f->arrays], &s[0])) Py_RETURN_NONE;
        if (f->zero != NULL && s[0] == 0.0)
            f = f->zero; /* no payload: the centre of mass is not read */
        else if (!km_point(args[f->arrays + 1], &s[1]))
            Py_RETURN_NONE;
    }
    PyObject *out = km_outputs(f, -1, views, o);
    if (out == NULL) return NULL;
    f->kernel(a, s, o);
    km_release(f, views);
    return out;
}

typedef struct {
    const km_function *f;
    Py_ssize_t start, stop;
    const double *a[KM_MAX_ARRAYS];
    const double *s;
    double *o[KM_MAX_OUTPUTS];
} km_range;

static void km_run(const km_range *r) {
    const km_function *f = r->f;
    const double *a[KM_MAX_ARRAYS];
    double *o[KM_MAX_OUTPUTS];
    for (Py_ssize_t i = r->start; i < r->stop; i++) {
        for (int k = 0; k < f->arrays; k++) a[k] = r->a[k] + i * KM_NJ;
        for (int k = 0; k < f->outputs; k++) o[k] = r->o[k] + i * f->sizes[k];
        f->kernel(a, r->s, o);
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

static int km_batch_array(PyObject *obj, Py_buffer *view, Py_ssize_t *n) {
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) return -1;
    if (!km_is_float64(view) || view->ndim != 2 || view->shape[1] != KM_NJ ||
        (*n >= 0 && view->shape[0] != *n)) {
        PyBuffer_Release(view);
        PyErr_Format(PyExc_ValueError, "expected C-contiguous float64 arrays of shape (N, %d)",
                     KM_NJ);
        return -1;
    }
    *n = view->shape[0];
    return 0;
}

/* N configurations: each output for all N, a C-contiguous (N, ...) array. */
static PyObject *km_batch(const km_function *f, PyObject *const *args, Py_ssize_t nargs) {
    Py_buffer inputs[KM_MAX_ARRAYS], views[KM_MAX_OUTPUTS];
    double s[KM_MAX_SHARED];
    km_range all;
    Py_ssize_t n = -1;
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
        if (km_batch_array(args[held], &inputs[held], &n) < 0) goto done;
        all.a[held] = (const double *)inputs[held].buf;
    }
    if (km_shared(f, args, s) < 0) goto done;
    if (f->zero != NULL && s[0] == 0.0) f = f->zero; /* as one configuration does */
    out = km_outputs(f, n, views, all.o);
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
    km_release(f, views);
done:
    while (held > 0) PyBuffer_Release(&inputs[--held]);
    return out;
}
