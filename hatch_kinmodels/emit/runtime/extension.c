/* Runtime of every compiled model extension (pasted below the mark).

   A generated extension defines, for each public function, a kernel (straight-line C
   over one configuration) and a km_function describing it, then calls km_call (one
   configuration) or km_batch (N configurations) from METH_FASTCALL entry points. The
   Python wrapper module has already checked the arguments (and raised the Python
   module's errors); these functions only read memory and write results:

   - one configuration: each per-configuration argument is read through the buffer
     protocol when it is a C-contiguous float64 vector of KM_NJ numbers, else as a
     sequence of numbers (any dtype, strides or a list); shared arguments (payload
     mass, centre of mass) are Python floats. The result is one bytearray holding
     every output, row-major, which the wrapper views with numpy.
   - a batch: C-contiguous float64 arrays of shape (N, KM_NJ); the result is one
     bytearray holding each output for all N configurations after the other (so each
     is a C-contiguous (N, ...) array); a payload mass of 0 runs the payload-free
     kernel, as one configuration does, so a batch equals its rows. The loop runs with the GIL released, split
     into contiguous ranges over HATCH_KINMODELS_THREADS threads (unset or 1: the
     calling thread only; an integer k: at most k threads; "auto": one per online
     CPU; a thread gets at least KM_MIN_CHUNK configurations). Every configuration
     is computed alone, so results do not depend on the number of threads.

   Only Python's own headers are needed (no numpy C API); on Python >= 3.11 the build
   defines Py_LIMITED_API (the buffer protocol is in the stable ABI from 3.11). */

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
    int shared;             /* shared numbers (payload mass first), after the arrays */
    int outputs;            /* outputs, each `sizes[k]` numbers per configuration */
    const Py_ssize_t *sizes;
    const struct km_function *zero; /* the payload-free variant, run when the mass is 0 */
} km_function;

static Py_ssize_t km_total(const km_function *f) {
    Py_ssize_t total = 0;
    for (int k = 0; k < f->outputs; k++) total += f->sizes[k];
    return total;
}

static int km_arity(const km_function *f, const char *suffix, Py_ssize_t nargs) {
    if (nargs == f->arrays + f->shared) return 0;
    PyErr_Format(PyExc_TypeError, "%s%s() takes %d arguments (%zd given)", f->name, suffix,
                 f->arrays + f->shared, nargs);
    return -1;
}

static int km_is_float64(const Py_buffer *view) {
    return view->itemsize == 8 && view->format != NULL &&
           (strcmp(view->format, "d") == 0 || strcmp(view->format, "=d") == 0);
}

/* KM_NJ numbers of `obj` into `dst`: a float64 buffer, else any sequence of numbers. */
static int km_vector(PyObject *obj, double *dst) {
    Py_buffer view;
    if (PyObject_GetBuffer(obj, &view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) == 0) {
        int fits = km_is_float64(&view) && view.len == (Py_ssize_t)(KM_NJ * sizeof(double));
        if (fits) memcpy(dst, view.buf, KM_NJ * sizeof(double));
        PyBuffer_Release(&view);
        if (fits) return 0;
    } else {
        PyErr_Clear();
    }
    if (PySequence_Size(obj) != KM_NJ) {
        if (!PyErr_Occurred())
            PyErr_Format(PyExc_ValueError, "expected %d numbers", KM_NJ);
        return -1;
    }
    for (Py_ssize_t i = 0; i < KM_NJ; i++) {
        PyObject *item = PySequence_GetItem(obj, i);
        if (item == NULL) return -1;
        dst[i] = PyFloat_AsDouble(item);
        Py_DECREF(item);
        if (dst[i] == -1.0 && PyErr_Occurred()) return -1;
    }
    return 0;
}

static int km_shared(const km_function *f, PyObject *const *args, double *s) {
    for (int k = 0; k < f->shared; k++) {
        s[k] = PyFloat_AsDouble(args[f->arrays + k]);
        if (s[k] == -1.0 && PyErr_Occurred()) return -1;
    }
    return 0;
}

/* One configuration: a bytearray holding every output. */
static PyObject *km_call(const km_function *f, PyObject *const *args, Py_ssize_t nargs) {
    double in[KM_MAX_ARRAYS][KM_NJ];
    const double *a[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED];
    double *o[KM_MAX_OUTPUTS];
    if (km_arity(f, "", nargs) < 0) return NULL;
    for (int k = 0; k < f->arrays; k++) {
        if (km_vector(args[k], in[k]) < 0) return NULL;
        a[k] = in[k];
    }
    if (km_shared(f, args, s) < 0) return NULL;
    PyObject *out = PyByteArray_FromStringAndSize(NULL, km_total(f) * (Py_ssize_t)sizeof(double));
    if (out == NULL) return NULL;
    double *buf = (double *)PyByteArray_AsString(out);
    for (int k = 0; k < f->outputs; k++) {
        o[k] = buf;
        buf += f->sizes[k];
    }
    f->kernel(a, s, o);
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

/* N configurations: a bytearray holding each output for all N, one after the other. */
static PyObject *km_batch(const km_function *f, PyObject *const *args, Py_ssize_t nargs) {
    Py_buffer views[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED];
    km_range all;
    Py_ssize_t n = -1, total;
    int held = 0;
    PyObject *out = NULL;
    double *buf;
    if (km_arity(f, "_batch", nargs) < 0) return NULL;
    long threads = km_threads_wanted();
    if (threads < 0) {
        PyErr_Format(PyExc_ValueError, "%s must be a positive integer or 'auto', got '%s'",
                     KM_THREADS_ENV, getenv(KM_THREADS_ENV));
        return NULL;
    }
    for (; held < f->arrays; held++) {
        if (km_batch_array(args[held], &views[held], &n) < 0) goto done;
        all.a[held] = (const double *)views[held].buf;
    }
    if (km_shared(f, args, s) < 0) goto done;
    if (f->zero != NULL && s[0] == 0.0) f = f->zero; /* as one configuration does */
    total = km_total(f);
    if (n > PY_SSIZE_T_MAX / (Py_ssize_t)sizeof(double) / total) {
        PyErr_NoMemory();
        goto done;
    }
    out = PyByteArray_FromStringAndSize(NULL, n * total * (Py_ssize_t)sizeof(double));
    if (out == NULL) goto done;
    buf = (double *)PyByteArray_AsString(out);
    for (int k = 0; k < f->outputs; k++) {
        all.o[k] = buf;
        buf += n * f->sizes[k];
    }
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
    while (held > 0) PyBuffer_Release(&views[--held]);
    return out;
}
