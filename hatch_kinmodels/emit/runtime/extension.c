/* Runtime of every compiled model extension, in named sections (emit/runtime: c_helper).

   A generated extension defines, for each public function, a kernel (straight-line C
   over one configuration), a km_function describing it and a km_entry naming its
   parameters, and two METH_FASTCALL | METH_KEYWORDS functions: the public one, with
   the Python module's name, text signature and docstring (so inspect.signature and
   help() show the Python module's), and `_<name>`, the strict one. km_dispatch takes
   the parameters by position or keyword and runs km_call (a model function, the seed's
   gravity function) or km_pose (the seed's pose function); both are inlined into the
   public function (KM_INLINE), where the descriptors are constants: its fast path is
   straight-line code with the counts and shapes folded in. When an argument is not in
   the fast form below, the public function calls the wrapper module's Python function
   bound to its name (`_bind`), which checks and converts the arguments as the Python
   module does (its errors, its order) and calls the strict function, which never falls
   back. The common call runs no Python code and, with out=, allocates nothing:

   - one configuration: each per-configuration argument must be an ndarray (exactly,
     no subclass) of float64 in native byte order, of shape (KM_SIZE(k),): KM_NQ for the
     configuration (the first), KM_NV for velocities, accelerations and torques (both
     KM_NJ for a fixed base), C-contiguous (the kernel reads an aligned one in place, all
     of its numbers before it writes an output, and a copy of one that is not aligned),
     the payload mass a float
     or int (None too for the seed's gravity function, the Python module's "no
     payload") and the centre of mass a tuple or list of 3 floats or ints; a payload
     mass of 0 runs the payload-free kernel (the centre of mass is not read). Without
     out, each output is a new C-contiguous, writable float64 array, returned alone or
     as a tuple: the outputs of one call are views, one after the other, into one new
     block (a small object of this runtime, never resized), as the Python module's are
     into one bytearray (an array that owns its data costs more to make and free).
   - out= (km_out, the rules of emit/runtime/outputs.py): one ndarray for one output,
     an exact tuple of them for several, each of the output's exact shape (a batch's
     with N first), native float64, C-contiguous, aligned and writeable, none sharing
     memory with another nor (a batch) with an input; the kernel writes into them and
     `out` itself is returned.
   - the seed's pose function, with q in the form above, no tool (tcp None) and out one
     of "pR", "T", "x", "p", "R" (an exact str), the whole result: (p, R, J), (T, J),
     (x, J) with x the position and the unit quaternion (w, x, y, z), w >= 0, computed
     as the wrapper's _quaternion does (the same operations in the same order, so the
     same numbers), (p, J) or (R, J). Anything else goes to the wrapper (the tool).
   - a batch: C-contiguous, aligned, native float64 ndarrays of shape (N, KM_SIZE(k)); each
     output, unless out= is given, a new C-contiguous (N, ...) array that owns its data
     (PyArray_SimpleNew); a payload mass of 0 runs the payload-free kernel, as one
     configuration does, so a batch equals its rows. The loop runs with the GIL
     released, split into contiguous ranges over the threads HATCH_KINMODELS_THREADS
     asks for (unset or "auto": one per online CPU; an integer k: at most k threads, 1:
     the calling thread only) when N is at least km_min_batch (KM_MIN_BATCH configurations
     of a Panda-sized kernel, fewer of a larger one: the same work), each claiming KM_CHUNK
     configurations at a time. Every configuration is computed alone, so results do not
     depend on the number of threads. A function with a wide kernel (km_wide) runs
     KM_LANES configurations per call of it, the rest one at a time: each lane the same
     operations as the kernel, so a batch still equals its rows bit for bit. A batch
     whose outputs are at least KM_STREAM_BYTES has the wide kernel store its large
     outputs non-temporally (km_streams, km_stream4): the same numbers, other stores.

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
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#ifndef _WIN32
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#endif

/* == section stand-ins: not pasted, each extension defines its own == */
#define KM_NJ 1
#define KM_NQ 1
#define KM_NV 1
#define KM_POSE /* as an extension with the seed's pose function does */
#define KM_ENTRIES 1 /* its public functions (km_entry) */

/* == section runtime: pasted after the extension's KM_NJ == */

#define KM_SIZE(k) ((k) == 0 ? KM_NQ : KM_NV) /* numbers of per-configuration argument k */
#define KM_NMAX (KM_NQ > KM_NV ? KM_NQ : KM_NV)

#define KM_MAX_ARRAYS 4
#define KM_MAX_SHARED 4
#define KM_MAX_OUTPUTS 4
#define KM_MAX_DIMS 8 /* of an output, the batch axis included */
#define KM_MIN_BATCH 2048 /* configurations at least for helper threads (README: measured) */
#define KM_BATCH_COST 127 /* statements of the kernel KM_MIN_BATCH was measured on (the Panda's
                             fk_jacobian): a kernel of c statements starts helper threads from
                             KM_MIN_BATCH * KM_BATCH_COST / c configurations on, the same work,
                             and at least two chunks */
#define KM_CHUNK 128     /* configurations a thread claims at a time */
#define KM_STREAM_BYTES (4L << 20) /* a batch's outputs (bytes) from which a wide kernel
                                      stores them non-temporally (README: measured) */
#define KM_MAX_THREADS 256
#define KM_THREADS_ENV "HATCH_KINMODELS_THREADS"

/* The one-configuration path of a public function: inlined into its entry point, where
   its descriptor is a constant, so the compiler folds its counts, sizes and shapes (no
   loop over arguments, no indirect call), as a hand-written function of it would. */
#define KM_INLINE static inline __attribute__((always_inline))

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
typedef unsigned long long km_u __attribute__((vector_size(8 * KM_LANES))); /* its bits */
/* stream: 0, or the outputs stored non-temporally (km_streams: bit 0, and bit k + 1 when
   output k's rows are 16 bytes off a multiple of 32) */
typedef void (*km_wide)(const double *(*a)[KM_MAX_ARRAYS], const double *s,
                        double *(*o)[KM_MAX_OUTPUTS], int stream);

/* Entries i..i+3 of output k in every lane (e0..e3 each over the lanes): on x86 a 4 x 4
   transpose (moves only) and one store of four doubles a lane, where one store a number
   (KM_STORE) made the stores a floating humanoid's mass matrix's largest cost. */
#ifdef KM_X86
/* r[l]: entries i..i+3 of lane l (the 4 x 4 transpose of e0..e3) */
KM_WIDE static inline void km_transpose4(km_v e0, km_v e1, km_v e2, km_v e3, __m256d r[4]) {
    const __m256d t0 = _mm256_unpacklo_pd((__m256d)e0, (__m256d)e1);
    const __m256d t1 = _mm256_unpackhi_pd((__m256d)e0, (__m256d)e1);
    const __m256d t2 = _mm256_unpacklo_pd((__m256d)e2, (__m256d)e3);
    const __m256d t3 = _mm256_unpackhi_pd((__m256d)e2, (__m256d)e3);
    r[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
    r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    r[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

KM_WIDE static inline void km_store4(double *(*o)[KM_MAX_OUTPUTS], int k, int i, km_v e0,
                                     km_v e1, km_v e2, km_v e3) {
    __m256d r[4];
    km_transpose4(e0, e1, e2, e3, r);
    _mm256_storeu_pd(o[0][k] + i, r[0]);
    _mm256_storeu_pd(o[1][k] + i, r[1]);
    _mm256_storeu_pd(o[2][k] + i, r[2]);
    _mm256_storeu_pd(o[3][k] + i, r[3]);
}

/* km_store4 with non-temporal stores, for a batch whose outputs do not fit in the caches
   (km_streams): no read of each line before it is written over, no eviction of other
   lines for it. o[l][k] + i must be 32-byte aligned: each line of 64 bytes is then written
   whole by two consecutive stores (the wide kernel's stores go from a row's first entry
   to its last), which the processor sends to memory at once; stores of 32 bytes across
   two lines, or of 16 bytes, made the floating humanoid's mass matrix batch slower than
   ordinary stores (0.84 against 0.80 us a row, measured; 0.70 with these). */
KM_WIDE static inline void km_stream4(double *(*o)[KM_MAX_OUTPUTS], int k, int i, km_v e0,
                                      km_v e1, km_v e2, km_v e3) {
    __m256d r[4];
    km_transpose4(e0, e1, e2, e3, r);
    _mm256_stream_pd(o[0][k] + i, r[0]);
    _mm256_stream_pd(o[1][k] + i, r[1]);
    _mm256_stream_pd(o[2][k] + i, r[2]);
    _mm256_stream_pd(o[3][k] + i, r[3]);
}

/* Entries i, i + 1 of output k in every lane, non-temporally (16-byte aligned): the first
   and last two entries of a row 16 bytes off a multiple of 32, whose groups of four
   (km_stream4) start at entry 2. */
KM_WIDE static inline void km_stream2(double *(*o)[KM_MAX_OUTPUTS], int k, int i, km_v e0,
                                      km_v e1) {
    const __m256d t0 = _mm256_unpacklo_pd((__m256d)e0, (__m256d)e1);
    const __m256d t1 = _mm256_unpackhi_pd((__m256d)e0, (__m256d)e1);
    _mm_stream_pd(o[0][k] + i, _mm256_castpd256_pd128(t0));
    _mm_stream_pd(o[1][k] + i, _mm256_castpd256_pd128(t1));
    _mm_stream_pd(o[2][k] + i, _mm256_extractf128_pd(t0, 1));
    _mm_stream_pd(o[3][k] + i, _mm256_extractf128_pd(t1, 1));
}

/* The non-temporal stores of a batch made visible to every thread (before its end). */
KM_WIDE static void km_fence(void) { _mm_sfence(); }
#else
KM_WIDE static inline void km_store4(double *(*o)[KM_MAX_OUTPUTS], int k, int i, km_v e0,
                                     km_v e1, km_v e2, km_v e3) {
    KM_STORE(o, k, i, e0);
    KM_STORE(o, k, i + 1, e1);
    KM_STORE(o, k, i + 2, e2);
    KM_STORE(o, k, i + 3, e3);
}
/* (only x86 streams: km_streams is 0 elsewhere) */
#define km_stream4 km_store4
KM_WIDE static inline void km_stream2(double *(*o)[KM_MAX_OUTPUTS], int k, int i, km_v e0,
                                      km_v e1) {
    KM_STORE(o, k, i, e0);
    KM_STORE(o, k, i + 1, e1);
}
#endif

/* The cosine and sine of KM_LANES numbers at once, every kernel's for its joint angles
   (km_sincos, printed by emit/c.py for each sin and cos of the kernel's arguments):
   fdlibm's algorithm (FreeBSD's e_rem_pio2.c, medium case, two steps: pi/2 to 118 bits;
   k_sin.c and k_cos.c with the reduction's tail), the same operations in each lane and in
   a kernel as in a wide one, so a batch equals its rows and every x86 or arm64 machine
   gives the same bits (no fused multiply-add: -ffp-contract=off). A lane whose reduction
   would not be exact (|x| >= 2^19 pi/2, not finite, or more than 49 bits cancelled) takes
   libm's cos and sin. Within 1 ulp of libm's correctly rounded results (tests/emit: about
   2% of them differ by 1 ulp); about a third of libm's time for seven angles. */
#define KM_SINCOS_BODY(x, c, s)                                                              \
    do {                                                                                     \
        const km_v km_magic_ = (km_v){0} + 0x1.8p52;                                         \
        const km_v km_t_ = (x) * 6.36619772367581382433e-01 + km_magic_;                     \
        const km_v km_n_ = km_t_ - km_magic_; /* the nearest integer to x 2/pi */            \
        const km_v km_r0_ = (x) - km_n_ * 1.57079632673412561417e+00;                        \
        const km_v km_w0_ = km_n_ * 6.07710050630396597660e-11;                              \
        const km_v km_r_ = km_r0_ - km_w0_;                                                  \
        const km_v km_w_ = km_n_ * 2.02226624879595063154e-21 - ((km_r0_ - km_r_) - km_w0_); \
        const km_v km_y_ = km_r_ - km_w_;                                                    \
        const km_v km_yt_ = (km_r_ - km_y_) - km_w_;                                         \
        const km_v km_z_ = km_y_ * km_y_, km_zz_ = km_z_ * km_z_, km_v_ = km_z_ * km_y_;     \
        const km_v km_rs_ = 8.33333333332248946124e-03 +                                     \
                            km_z_ * (-1.98412698298579493134e-04 +                           \
                                     km_z_ * 2.75573137070700676789e-06) +                   \
                            km_z_ * km_zz_ *                                                 \
                                (-2.50507602534068634195e-08 +                               \
                                 km_z_ * 1.58969099521155010221e-10);                        \
        const km_v km_sn_ =                                                                  \
            km_y_ - ((km_z_ * (0.5 * km_yt_ - km_v_ * km_rs_) - km_yt_) -                    \
                     km_v_ * -1.66666666666666324348e-01);                                   \
        const km_v km_rc_ =                                                                  \
            km_z_ * (4.16666666666666019037e-02 +                                            \
                     km_z_ * (-1.38888888888741095749e-03 +                                  \
                              km_z_ * 2.48015872894767294178e-05)) +                         \
            km_zz_ * km_zz_ *                                                                \
                (-2.75573143513906633035e-07 +                                               \
                 km_z_ * (2.08757232129817482790e-09 + km_z_ * -1.13596475577881948265e-11)); \
        const km_v km_hz_ = 0.5 * km_z_, km_wc_ = 1.0 - km_hz_;                              \
        const km_v km_cs_ =                                                                  \
            km_wc_ + (((1.0 - km_wc_) - km_hz_) + (km_z_ * km_rc_ - km_y_ * km_yt_));        \
        /* the quadrant n mod 4, from m = n - 4 round(n / 4) in {-2, ..., 2} (exact where the \
           result is kept: |n| < 2^20), in floating point (no integer vector arithmetic, which \
           AVX lacks): an odd n swaps them, sin's sign flips for n mod 4 in {2, 3}, cos's for \
           {1, 2} */                                                                         \
        const km_v km_f4_ = (km_n_ * 0.25 + km_magic_) - km_magic_;                          \
        const km_v km_m_ = km_n_ - 4.0 * km_f4_, km_mm_ = km_m_ * km_m_;                     \
        const km_u km_swap_ = (km_u)(km_mm_ == 1.0), km_two_ = (km_u)(km_mm_ == 4.0);        \
        const km_u km_sign_ = (km_u){0} + 0x8000000000000000u;                               \
        const km_u km_sf_ = (km_two_ | (km_u)(km_m_ == -1.0)) & km_sign_;                    \
        const km_u km_cf_ = (km_two_ | (km_u)(km_m_ == 1.0)) & km_sign_;                     \
        km_u km_sb_, km_cb_, km_xb_, km_yb_;                                                 \
        memcpy(&km_sb_, &km_sn_, sizeof km_sb_);                                             \
        memcpy(&km_cb_, &km_cs_, sizeof km_cb_);                                             \
        const km_u km_so_ = ((km_sb_ & ~km_swap_) | (km_cb_ & km_swap_)) ^ km_sf_;           \
        const km_u km_co_ = ((km_cb_ & ~km_swap_) | (km_sb_ & km_swap_)) ^ km_cf_;           \
        memcpy(&(s), &km_so_, sizeof km_so_);                                                \
        memcpy(&(c), &km_co_, sizeof km_co_);                                                \
        /* |x| and |y|, to find the lanes libm takes */                                      \
        const km_u km_abs_ = (km_u){0} + 0x7fffffffffffffffu;                                \
        km_v km_ax_, km_ay_;                                                                 \
        memcpy(&km_xb_, &(x), sizeof km_xb_);                                                \
        memcpy(&km_yb_, &km_y_, sizeof km_yb_);                                              \
        km_xb_ &= km_abs_;                                                                   \
        km_yb_ &= km_abs_;                                                                   \
        memcpy(&km_ax_, &km_xb_, sizeof km_ax_);                                             \
        memcpy(&km_ay_, &km_yb_, sizeof km_ay_);                                             \
        const km_u km_bad_ =                                                                 \
            (km_u) ~(km_ax_ < 823549.6653813595) | (km_u)(km_ay_ * 0x1p49 < km_ax_);         \
        for (int km_l_ = 0; km_l_ < KM_LANES; km_l_++)                                       \
            if (km_bad_[km_l_]) (c)[km_l_] = cos((x)[km_l_]), (s)[km_l_] = sin((x)[km_l_]);  \
    } while (0)

/* km_sincos(n, x, c, s): the cosines and sines of x[0..n), n a multiple of KM_LANES; on
   x86 compiled for AVX too, which runs where the processor has it (the same numbers). */
#define KM_SINCOS_LOOP                                   \
    for (int j = 0; j < n; j += KM_LANES) {              \
        km_v xv, cv, sv;                                 \
        memcpy(&xv, x + j, sizeof xv);                   \
        KM_SINCOS_BODY(xv, cv, sv);                      \
        memcpy(c + j, &cv, sizeof cv);                   \
        memcpy(s + j, &sv, sizeof sv);                   \
    }
#ifdef KM_X86
KM_WIDE static void km_sincos_avx(int n, const double *x, double *c, double *s) {
    KM_SINCOS_LOOP
}

/* The same for a kernel compiled for AVX (x_<name>), inlined into it, over vectors (its
   angles in registers: an array of them written number by number and read four at a time
   waited for the stores): two vectors at once, x_a and x_b (km_sincos2_x), each statement
   of KM_SINCOS_BODY for both (the long chains of dependent operations of the two overlap,
   where one vector after the other, with its lane checks between, did not), then the
   lanes libm takes; one alone by kmv_sincos. Each lane the same operations, so the same
   numbers as KM_SINCOS_BODY. */
KM_WIDE KM_INLINE void km_sincos2_x(km_v x_a, km_v x_b, km_v *c_a, km_v *s_a, km_v *c_b,
                                    km_v *s_b) {
    const km_v magic = (km_v){0} + 0x1.8p52;
    const km_u sign = (km_u){0} + 0x8000000000000000u, abs = (km_u){0} + 0x7fffffffffffffffu;
    {
        const km_v t_a = x_a * 6.36619772367581382433e-01 + magic;
        const km_v t_b = x_b * 6.36619772367581382433e-01 + magic;
        const km_v n_a = t_a - magic, n_b = t_b - magic;
        const km_v r0_a = x_a - n_a * 1.57079632673412561417e+00;
        const km_v r0_b = x_b - n_b * 1.57079632673412561417e+00;
        const km_v w0_a = n_a * 6.07710050630396597660e-11;
        const km_v w0_b = n_b * 6.07710050630396597660e-11;
        const km_v r_a = r0_a - w0_a, r_b = r0_b - w0_b;
        const km_v w_a = n_a * 2.02226624879595063154e-21 - ((r0_a - r_a) - w0_a);
        const km_v w_b = n_b * 2.02226624879595063154e-21 - ((r0_b - r_b) - w0_b);
        const km_v y_a = r_a - w_a, y_b = r_b - w_b;
        const km_v yt_a = (r_a - y_a) - w_a, yt_b = (r_b - y_b) - w_b;
        const km_v z_a = y_a * y_a, z_b = y_b * y_b;
        const km_v zz_a = z_a * z_a, zz_b = z_b * z_b;
        const km_v v_a = z_a * y_a, v_b = z_b * y_b;
        const km_v rs_a = 8.33333333332248946124e-03 +
                          z_a * (-1.98412698298579493134e-04 + z_a * 2.75573137070700676789e-06) +
                          z_a * zz_a *
                              (-2.50507602534068634195e-08 + z_a * 1.58969099521155010221e-10);
        const km_v rs_b = 8.33333333332248946124e-03 +
                          z_b * (-1.98412698298579493134e-04 + z_b * 2.75573137070700676789e-06) +
                          z_b * zz_b *
                              (-2.50507602534068634195e-08 + z_b * 1.58969099521155010221e-10);
        const km_v sn_a = y_a - ((z_a * (0.5 * yt_a - v_a * rs_a) - yt_a) -
                                 v_a * -1.66666666666666324348e-01);
        const km_v sn_b = y_b - ((z_b * (0.5 * yt_b - v_b * rs_b) - yt_b) -
                                 v_b * -1.66666666666666324348e-01);
        const km_v rc_a =
            z_a * (4.16666666666666019037e-02 +
                   z_a * (-1.38888888888741095749e-03 + z_a * 2.48015872894767294178e-05)) +
            zz_a * zz_a *
                (-2.75573143513906633035e-07 +
                 z_a * (2.08757232129817482790e-09 + z_a * -1.13596475577881948265e-11));
        const km_v rc_b =
            z_b * (4.16666666666666019037e-02 +
                   z_b * (-1.38888888888741095749e-03 + z_b * 2.48015872894767294178e-05)) +
            zz_b * zz_b *
                (-2.75573143513906633035e-07 +
                 z_b * (2.08757232129817482790e-09 + z_b * -1.13596475577881948265e-11));
        const km_v hz_a = 0.5 * z_a, hz_b = 0.5 * z_b;
        const km_v wc_a = 1.0 - hz_a, wc_b = 1.0 - hz_b;
        const km_v cs_a = wc_a + (((1.0 - wc_a) - hz_a) + (z_a * rc_a - y_a * yt_a));
        const km_v cs_b = wc_b + (((1.0 - wc_b) - hz_b) + (z_b * rc_b - y_b * yt_b));
        const km_v f4_a = (n_a * 0.25 + magic) - magic, f4_b = (n_b * 0.25 + magic) - magic;
        const km_v m_a = n_a - 4.0 * f4_a, m_b = n_b - 4.0 * f4_b;
        const km_v mm_a = m_a * m_a, mm_b = m_b * m_b;
        const km_u swap_a = (km_u)(mm_a == 1.0), swap_b = (km_u)(mm_b == 1.0);
        const km_u two_a = (km_u)(mm_a == 4.0), two_b = (km_u)(mm_b == 4.0);
        const km_u sf_a = (two_a | (km_u)(m_a == -1.0)) & sign;
        const km_u sf_b = (two_b | (km_u)(m_b == -1.0)) & sign;
        const km_u cf_a = (two_a | (km_u)(m_a == 1.0)) & sign;
        const km_u cf_b = (two_b | (km_u)(m_b == 1.0)) & sign;
        km_u sb_a, sb_b, cb_a, cb_b, xb_a, xb_b, yb_a, yb_b;
        memcpy(&sb_a, &sn_a, sizeof sb_a);
        memcpy(&sb_b, &sn_b, sizeof sb_b);
        memcpy(&cb_a, &cs_a, sizeof cb_a);
        memcpy(&cb_b, &cs_b, sizeof cb_b);
        const km_u so_a = ((sb_a & ~swap_a) | (cb_a & swap_a)) ^ sf_a;
        const km_u so_b = ((sb_b & ~swap_b) | (cb_b & swap_b)) ^ sf_b;
        const km_u co_a = ((cb_a & ~swap_a) | (sb_a & swap_a)) ^ cf_a;
        const km_u co_b = ((cb_b & ~swap_b) | (sb_b & swap_b)) ^ cf_b;
        memcpy(s_a, &so_a, sizeof so_a);
        memcpy(s_b, &so_b, sizeof so_b);
        memcpy(c_a, &co_a, sizeof co_a);
        memcpy(c_b, &co_b, sizeof co_b);
        km_v ax_a, ax_b, ay_a, ay_b;
        memcpy(&xb_a, &x_a, sizeof xb_a);
        memcpy(&xb_b, &x_b, sizeof xb_b);
        memcpy(&yb_a, &y_a, sizeof yb_a);
        memcpy(&yb_b, &y_b, sizeof yb_b);
        xb_a &= abs, xb_b &= abs, yb_a &= abs, yb_b &= abs;
        memcpy(&ax_a, &xb_a, sizeof ax_a);
        memcpy(&ax_b, &xb_b, sizeof ax_b);
        memcpy(&ay_a, &yb_a, sizeof ay_a);
        memcpy(&ay_b, &yb_b, sizeof ay_b);
        const km_u bad_a = (km_u) ~(ax_a < 823549.6653813595) | (km_u)(ay_a * 0x1p49 < ax_a);
        const km_u bad_b = (km_u) ~(ax_b < 823549.6653813595) | (km_u)(ay_b * 0x1p49 < ax_b);
        const km_u bad = bad_a | bad_b;
        if (bad[0] | bad[1] | bad[2] | bad[3])
            for (int l = 0; l < KM_LANES; l++) {
                if (bad_a[l]) (*c_a)[l] = cos(x_a[l]), (*s_a)[l] = sin(x_a[l]);
                if (bad_b[l]) (*c_b)[l] = cos(x_b[l]), (*s_b)[l] = sin(x_b[l]);
            }
    }
}
#endif
static void km_sincos(int n, const double *x, double *c, double *s) {
#ifdef KM_X86
    if (KM_HAVE_WIDE()) {
        km_sincos_avx(n, x, c, s);
        return;
    }
#endif
    KM_SINCOS_LOOP
}

KM_WIDE static inline void kmv_sincos(km_v x, km_v *c, km_v *s) { KM_SINCOS_BODY(x, *c, *s); }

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
    int none_is_zero;       /* a mass or point of None is no payload (the seed's gravity) */
    int out;                /* a model function: takes out= and batches */
    km_wide wide;           /* NULL, or the wide kernel a batch runs, KM_LANES at a time */
    km_kernel fast;         /* NULL, or the kernel compiled for AVX (x86), run where it can */
    long cost;              /* statements of the kernel (bindings and stored outputs) */
} km_function;

/* The configurations from which a batch of f starts helper threads (KM_BATCH_COST). */
static npy_intp km_min_batch(const km_function *f) {
    npy_intp n = f->cost > KM_BATCH_COST ? KM_MIN_BATCH * KM_BATCH_COST / f->cost : KM_MIN_BATCH;
    return n < 2 * KM_CHUNK ? 2 * KM_CHUNK : n;
}

/* The kernel that computes one configuration of `f` here: its fast one where it can run. */
KM_INLINE km_kernel km_one(const km_function *f) {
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

/* The results of one function's last calls (one configuration), kept to be written over
   by a later call once nothing else holds them (km_result). */
#define KM_POOL 4
typedef struct {
    PyObject *kept[KM_POOL];
    int next; /* the slot a new result takes when none is free */
} km_pool;

/* `obj`, array k of a kept result, as km_views made it and as nothing but the result
   holds it: an exact ndarray with no other reference and no weak reference, of shape `d`,
   C-contiguous, aligned, writeable, native float64, its data at `data`. */
static int km_untouched(PyObject *obj, const npy_intp *d, const double *data) {
    if (!PyArray_CheckExact(obj) || Py_REFCNT(obj) != 1) return 0;
    PyArrayObject *a = (PyArrayObject *)obj;
    if (((PyArrayObject_fields *)obj)->weakreflist != NULL) return 0;
    if (PyArray_NDIM(a) != (int)d[0] || PyArray_DATA(a) != (void *)data) return 0;
    for (npy_intp j = 0; j < d[0]; j++)
        if (PyArray_DIM(a, (int)j) != d[1 + j]) return 0;
    int flags = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED | NPY_ARRAY_WRITEABLE;
    return PyArray_TYPE(a) == NPY_DOUBLE && PyArray_ISNOTSWAPPED(a) && PyArray_CHKFLAGS(a, flags);
}

/* `kept` (a result: one array, or a tuple of `count`) written over as the result of this
   call, o[k] its data: 1 when nothing but the pool holds it or its arrays or their block
   (no view: a view's base is the block), and it is as it was made; else 0. */
static int km_reusable(PyObject *kept, const npy_intp *const *dims, int count, double **o) {
    if (Py_REFCNT(kept) != 1) return 0;
    PyObject *arrays[KM_MAX_OUTPUTS] = {NULL};
    if (count == 1) {
        arrays[0] = kept;
    } else {
        if (!PyTuple_CheckExact(kept) || PyTuple_Size(kept) != count) return 0;
        for (int k = 0; k < count; k++) arrays[k] = PyTuple_GetItem(kept, k);
    }
    if (arrays[0] == NULL || !PyArray_CheckExact(arrays[0])) return 0;
    PyObject *block = PyArray_BASE((PyArrayObject *)arrays[0]);
    if (block == NULL || Py_TYPE(block) != km_block || Py_REFCNT(block) != count) return 0;
    double *data = (double *)((char *)block + KM_BLOCK_HEAD);
    npy_intp total = 0;
    for (int k = 0; k < count; k++) {
        if (!km_untouched(arrays[k], dims[k], data + total)) return 0;
        o[k] = data + total;
        npy_intp size = 1;
        for (npy_intp j = 0; j < dims[k][0]; j++) size *= dims[k][1 + j];
        total += size;
    }
    return Py_SIZE(block) == total;
}

/* The result of one configuration: `count` arrays of the shapes dims[k] (alone, or a
   tuple), o[k] their data. A result of this function's last KM_POOL calls that nothing
   else holds any more is written over and returned again (a loop that keeps each result
   until the next call, or drops it, allocates nothing); else new views into one new
   block (km_views), kept in `pool`. A new reference, NULL on error. */
static PyObject *km_result(km_pool *pool, const npy_intp *const *dims, int count, double **o) {
    PyObject *arrays[KM_MAX_OUTPUTS], *result;
    for (int j = 0; j < KM_POOL; j++)
        if (pool->kept[j] != NULL && km_reusable(pool->kept[j], dims, count, o)) {
            Py_INCREF(pool->kept[j]);
            return pool->kept[j];
        }
    if (km_views(dims, count, arrays, o) < 0) return NULL;
    result = count == 1 ? arrays[0] : km_tuple(arrays, count);
    if (result == NULL) return NULL;
    int slot = pool->next;
    for (int j = 0; j < KM_POOL; j++)
        if (pool->kept[j] == NULL || Py_REFCNT(pool->kept[j]) == 1) {
            slot = j; /* an empty slot, or one holding a result that cannot be reused */
            break;
        }
    pool->next = (slot + 1) % KM_POOL;
    Py_INCREF(result);
    PyObject *old = pool->kept[slot];
    pool->kept[slot] = result;
    Py_XDECREF(old);
    return result;
}

/* The outputs of f (n < 0: one configuration, as views; else each a new (n, ...) array),
   o[k] their data; the result alone or as a tuple. NULL on error (nothing held). */
static PyObject *km_outputs(const km_function *f, npy_intp n, double **o, km_pool *pool) {
    PyObject *arrays[KM_MAX_OUTPUTS];
    const npy_intp *dims[KM_MAX_OUTPUTS];
    const npy_intp *d = f->dims;
    for (int k = 0; k < f->outputs; k++, d += 1 + d[0]) dims[k] = d;
    if (n < 0) {
        return km_result(pool, dims, f->outputs, o);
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

/* An ndarray (exactly) of native float64 with `nd` dimensions, the last `size` (and the
   first n when nd is 2 and n >= 0), C-contiguous, and aligned when `aligned`. */
KM_INLINE int km_fits(PyObject *obj, int nd, npy_intp n, int aligned, npy_intp size) {
    if (!PyArray_CheckExact(obj)) return 0;
    PyArrayObject *a = (PyArrayObject *)obj;
    int flags = NPY_ARRAY_C_CONTIGUOUS | (aligned ? NPY_ARRAY_ALIGNED : 0);
    return PyArray_NDIM(a) == nd && PyArray_DIM(a, nd - 1) == size &&
           (nd == 1 || n < 0 || PyArray_DIM(a, 0) == n) && PyArray_TYPE(a) == NPY_DOUBLE &&
           PyArray_CHKFLAGS(a, flags) && PyArray_ISNOTSWAPPED(a);
}

/* `size` numbers of `obj` into `dst` when it is one configuration in the fast form: 1,
   else 0. */
KM_INLINE int km_vector(PyObject *obj, double *dst, npy_intp size) {
    if (!km_fits(obj, 1, -1, 0, size)) return 0;
    memcpy(dst, PyArray_DATA((PyArrayObject *)obj), (size_t)size * sizeof(double));
    return 1;
}

/* The `size` numbers of `obj` when it is one configuration in the fast form: its own when
   it is aligned (a kernel reads all of its arguments before it writes an output, so an
   output may be the same memory), else copied into `dst`; NULL when it is not. */
KM_INLINE const double *km_numbers(PyObject *obj, double *dst, npy_intp size) {
    if (!km_fits(obj, 1, -1, 0, size)) return NULL;
    const double *data = (const double *)PyArray_DATA((PyArrayObject *)obj);
    if (PyArray_CHKFLAGS((PyArrayObject *)obj, NPY_ARRAY_ALIGNED)) return data;
    memcpy(dst, data, (size_t)size * sizeof(double));
    return dst;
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

/* The bytes [start, stop) of an ndarray (C-contiguous: all of its memory). */
typedef struct {
    const char *start, *stop;
} km_span;

KM_INLINE km_span km_span_of(PyObject *array, npy_intp count) { /* `count` doubles */
    km_span span;
    span.start = (const char *)PyArray_DATA((PyArrayObject *)array);
    span.stop = span.start + count * (npy_intp)sizeof(double);
    return span;
}

KM_INLINE int km_overlap(km_span a, km_span b) {
    return a.start < a.stop && b.start < b.stop && a.start < b.stop && b.start < a.stop;
}

/* `obj` as output `d` (its number of dimensions, then its shape; n >= 0: a batch's (n,
   ...)): an ndarray of native float64 of exactly that shape, C-contiguous, aligned and
   writeable. Its data into `data`: 1, else 0. */
KM_INLINE int km_out_array(PyObject *obj, const npy_intp *d, npy_intp n, double **data) {
    if (!PyArray_Check(obj)) return 0;
    PyArrayObject *a = (PyArrayObject *)obj;
    int j = 0;
    if (PyArray_NDIM(a) != (int)d[0] + (n >= 0)) return 0;
    if (n >= 0 && PyArray_DIM(a, j++) != n) return 0;
    for (npy_intp i = 0; i < d[0]; i++)
        if (PyArray_DIM(a, j++) != d[1 + i]) return 0;
    int flags = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED | NPY_ARRAY_WRITEABLE;
    if (PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_ISNOTSWAPPED(a) || !PyArray_CHKFLAGS(a, flags))
        return 0;
    *data = (double *)PyArray_DATA(a);
    return 1;
}

/* The `out=` of f as the wrapper's _outs accepts it (emit/runtime/outputs.py): one array
   for one output, else an exact tuple of one per output, none sharing memory with another
   nor (a batch) with the `arrays` inputs; their data into o. 1, else 0 (the wrapper then
   raises). */
KM_INLINE int km_out(const km_function *f, PyObject *out, npy_intp n, PyObject *const *inputs,
                  double **o) {
    PyObject *items[KM_MAX_OUTPUTS];
    km_span spans[KM_MAX_OUTPUTS + KM_MAX_ARRAYS];
    const npy_intp *d = f->dims;
    if (f->outputs == 1) {
        items[0] = out;
    } else {
        if (!PyTuple_CheckExact(out) || PyTuple_Size(out) != f->outputs) return 0;
        for (int k = 0; k < f->outputs; k++) items[k] = PyTuple_GetItem(out, k);
    }
    for (int k = 0; k < f->outputs; k++, d += 1 + d[0]) {
        if (!km_out_array(items[k], d, n, &o[k])) return 0;
        spans[k] = km_span_of(items[k], f->sizes[k] * (n >= 0 ? n : 1)); /* (its shape) */
        for (int j = 0; j < k; j++)
            if (km_overlap(spans[j], spans[k])) return 0;
        for (int j = 0; n >= 0 && j < f->arrays; j++) /* (one configuration: copied first) */
            if (km_overlap(km_span_of(inputs[j], KM_SIZE(j) * n), spans[k])) return 0;
    }
    return 1;
}

typedef struct {
    const km_function *f;
    Py_ssize_t start, stop;
    const double *a[KM_MAX_ARRAYS];
    const double *s;
    double *o[KM_MAX_OUTPUTS];
    int stream; /* the wide kernel's `stream` (km_streams) */
} km_range;

/* The `stream` of f's wide kernel over a batch of n, outputs at o[k]: 0 (ordinary stores),
   or, on x86, when the outputs are at least KM_STREAM_BYTES together (more than the
   caches keep for it: ordinary stores first read each line from memory, and evict others
   for it) and every output's rows are 16-byte aligned with a multiple of four entries (so
   all rows alike, 0 or 16 bytes off a multiple of 32): bit 0, and bit k + 1 for an output
   whose rows are 16 bytes off (the wide kernel then starts its groups of four at entry
   2). The wide kernel's small outputs keep ordinary stores (emit/c.py: STREAM_ENTRIES). */
static int km_streams(const km_function *f, npy_intp n, double *const *o) {
#ifdef KM_X86
    double bytes = 0.0;
    int stream = 1;
    if (f->wide == NULL) return 0;
    for (int k = 0; k < f->outputs; k++) {
        if (((size_t)o[k] & 15u) != 0 || f->sizes[k] % 4 != 0) return 0;
        stream |= (int)(((size_t)o[k] >> 4) & 1u) << (k + 1);
        bytes += (double)n * (double)f->sizes[k] * (double)sizeof(double);
    }
    return bytes >= (double)KM_STREAM_BYTES ? stream : 0;
#else
    (void)f;
    (void)n;
    (void)o;
    return 0;
#endif
}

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
            f->wide(a, r->s, o, r->stream);
        }
#ifdef KM_X86
        if (r->stream) km_fence();
#endif
    }
    km_kernel one = km_one(f);
    for (; i < r->stop; i++) { /* the rest (all without a wide kernel): one at a time */
        for (int k = 0; k < f->arrays; k++) a[0][k] = r->a[k] + i * KM_SIZE(k);
        for (int k = 0; k < f->outputs; k++) o[0][k] = r->o[k] + i * f->sizes[k];
        one(a[0], r->s, o[0]);
    }
}

/* The number of threads HATCH_KINMODELS_THREADS asks for a batch of n (one per online
   CPU when unset or "auto", asked of the system once; 1 below `least`); -1: invalid. */
static long km_threads_wanted(npy_intp n, npy_intp least) {
    const char *env = getenv(KM_THREADS_ENV);
    if (env == NULL || env[0] == '\0' || strcmp(env, "auto") == 0) {
#ifdef _WIN32
        (void)n;
        (void)least;
        return 1;
#else
        static long cpus = 0; /* (a race writes the same number) */
        if (n < least) return 1;
        if (cpus == 0) cpus = sysconf(_SC_NPROCESSORS_ONLN);
        return cpus > 0 ? cpus : 1;
#endif
    }
    char *end = NULL;
    long k = strtol(env, &end, 10);
    if (end == env || *end != '\0' || k < 1) return -1;
    return k;
}

#ifndef _WIN32
/* A batch shared by the calling thread and its helpers: each claims the next KM_CHUNK
   configurations until none is left, so a helper the system starts late (a busy machine)
   costs nothing but its start: the calling thread does the work meanwhile and then waits
   only for the chunks in progress. On the heap, freed by the last of them to leave
   (helpers are detached; one that starts after the end claims nothing). */
typedef struct {
    km_range all;
    double shared[KM_MAX_SHARED];
    npy_intp n;
    npy_intp next; /* atomic: the first configuration not claimed */
    npy_intp done; /* atomic: configurations computed */
    int refs;      /* atomic: threads holding the job */
} km_job;

static void km_work(km_job *job) {
    for (;;) {
        npy_intp i = __atomic_fetch_add(&job->next, (npy_intp)KM_CHUNK, __ATOMIC_RELAXED);
        if (i >= job->n) return;
        km_range r = job->all;
        r.start = i;
        r.stop = i + KM_CHUNK < job->n ? i + KM_CHUNK : job->n;
        km_run(&r);
        __atomic_fetch_add(&job->done, r.stop - r.start, __ATOMIC_RELEASE);
    }
}

static void km_leave(km_job *job) {
    if (__atomic_sub_fetch(&job->refs, 1, __ATOMIC_ACQ_REL) == 0) free(job);
}

static void *km_thread(void *arg) {
    km_work((km_job *)arg);
    km_leave((km_job *)arg);
    return NULL;
}
#endif

/* Configurations [0, n) over the calling thread and up to `threads` - 1 helpers. */
static void km_split(const km_range *all, Py_ssize_t n, long threads) {
#ifdef _WIN32
    (void)n;
    (void)threads;
    km_run(all);
#else
    km_job *job = (km_job *)malloc(sizeof(km_job));
    pthread_attr_t attr;
    if (job == NULL || pthread_attr_init(&attr) != 0) {
        free(job);
        km_run(all);
        return;
    }
    job->all = *all;
    for (int k = 0; k < all->f->shared; k++) job->shared[k] = all->s[k];
    job->all.s = job->shared;
    job->n = n;
    job->next = job->done = 0;
    job->refs = 1;
    pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
    for (long t = 1; t < threads; t++) {
        pthread_t id;
        __atomic_add_fetch(&job->refs, 1, __ATOMIC_RELAXED);
        if (pthread_create(&id, &attr, km_thread, job) != 0) {
            __atomic_sub_fetch(&job->refs, 1, __ATOMIC_RELAXED);
            break; /* the threads started (or this one) do it all */
        }
    }
    pthread_attr_destroy(&attr);
    km_work(job);
    while (__atomic_load_n(&job->done, __ATOMIC_ACQUIRE) < n) sched_yield();
    km_leave(job);
#endif
}

/* f over n configurations (a[k], o[k] the first's), with the GIL released, split over the
   threads HATCH_KINMODELS_THREADS asks for (from km_min_batch(f) configurations on);
   -1 (ValueError) on a bad setting, before anything is computed. */
static int km_loop(const km_function *f, npy_intp n, const double *const *a, const double *s,
                   double *const *o) {
    const npy_intp least = km_min_batch(f);
    long threads = km_threads_wanted(n, least);
    if (threads < 0) {
        PyErr_Format(PyExc_ValueError, "%s must be a positive integer or 'auto', got '%s'",
                     KM_THREADS_ENV, getenv(KM_THREADS_ENV));
        return -1;
    }
    km_range all;
    all.f = f;
    all.s = s;
    all.start = 0;
    all.stop = n;
    for (int k = 0; k < f->arrays; k++) all.a[k] = a[k];
    for (int k = 0; k < f->outputs; k++) all.o[k] = o[k];
    all.stream = km_streams(f, n, o);
    if (n < least) threads = 1;
    if (threads > n / KM_CHUNK) threads = n / KM_CHUNK;
    if (threads > KM_MAX_THREADS) threads = KM_MAX_THREADS;
    if (threads < 1) threads = 1;
    Py_BEGIN_ALLOW_THREADS
    if (threads == 1)
        km_run(&all);
    else
        km_split(&all, n, threads);
    Py_END_ALLOW_THREADS
    return 0;
}

/* The pool of kept results of public function `slot` (km_entry.slot) of `module`. */
static km_pool *km_pool_of(PyObject *module, int slot);

/* A batch of model function f (its first argument has two dimensions) over its
   parameters `args`, as km_call's: the outputs, or None (the wrapper's form). */
static PyObject *km_batch(const km_function *f, PyObject *const *args) {
    const double *a[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED] = {0.0, 0.0, 0.0, 0.0};
    double *o[KM_MAX_OUTPUTS];
    const npy_intp n = PyArray_DIM((PyArrayObject *)args[0], 0);
    for (int k = 0; k < f->arrays; k++) {
        if (args[k] == NULL || !km_fits(args[k], 2, n, 1, KM_SIZE(k))) Py_RETURN_NONE;
        a[k] = (const double *)PyArray_DATA((PyArrayObject *)args[k]);
    }
    const km_function *run = f;
    if (f->shared) {
        PyObject *mass = args[f->arrays], *point = args[f->arrays + 1];
        if (mass == NULL || (f->none_is_zero && mass == Py_None))
            s[0] = 0.0;
        else if (!km_number(mass, &s[0]))
            Py_RETURN_NONE;
        /* a batch reads the centre of mass even without a payload (its check of every
           argument) */
        if (point != NULL && !(f->none_is_zero && point == Py_None) && !km_point(point, &s[1]))
            Py_RETURN_NONE;
        if (f->zero != NULL && s[0] == 0.0) run = f->zero;
    }
    PyObject *out = args[f->arrays + (f->shared ? 2 : 0)];
    if (out == NULL || out == Py_None) {
        out = km_outputs(run, n, o, NULL);
        if (out == NULL) return NULL;
    } else {
        if (!km_out(run, out, n, args, o)) Py_RETURN_NONE;
        Py_INCREF(out);
    }
    if (km_loop(run, n, a, s, o) < 0) {
        Py_DECREF(out);
        return NULL;
    }
    return out;
}

/* A model function (or the seed's gravity function) over its parameters `args` (NULL: not
   given): the arrays, then (payload functions) the mass and the centre of mass, then (a
   model function) out. One configuration or (a model function, km_batch) a batch of N in
   the fast form: the outputs, written into `out` when it is given (and `out` returned),
   else new arrays (one configuration's from the pool of public function `slot` of
   `module`). None when an argument is not in that form (the wrapper then checks and
   converts it, with the Python module's errors). Inlined into each entry point (`f` a
   constant there): the payload-free variant has the same outputs, so the output checks
   and shapes are f's. */
KM_INLINE PyObject *km_call(const km_function *f, PyObject *const *args, PyObject *module,
                            int slot) {
    double in[KM_MAX_ARRAYS][KM_NMAX];
    const double *a[KM_MAX_ARRAYS];
    double s[KM_MAX_SHARED] = {0.0, 0.0, 0.0, 0.0};
    double *o[KM_MAX_OUTPUTS];
    PyObject *q = args[0];
    if (q == NULL || !PyArray_CheckExact(q)) Py_RETURN_NONE;
    const int nd = PyArray_NDIM((PyArrayObject *)q);
    if (nd != 1) {
        if (nd == 2 && f->out) return km_batch(f, args);
        Py_RETURN_NONE;
    }
    for (int k = 0; k < f->arrays; k++)
        if (args[k] == NULL || (a[k] = km_numbers(args[k], in[k], KM_SIZE(k))) == NULL)
            Py_RETURN_NONE;
    int zero = 0; /* run f->zero */
    if (f->shared) {
        PyObject *mass = args[f->arrays], *point = args[f->arrays + 1];
        if (mass == NULL || (f->none_is_zero && mass == Py_None))
            s[0] = 0.0;
        else if (!km_number(mass, &s[0]))
            Py_RETURN_NONE;
        /* no payload: one configuration does not read the centre of mass (the Python
           module's `if not load`) */
        const int read = f->zero == NULL || s[0] != 0.0;
        if (read && point != NULL && !(f->none_is_zero && point == Py_None) &&
            !km_point(point, &s[1]))
            Py_RETURN_NONE;
        zero = f->zero != NULL && s[0] == 0.0;
    }
    PyObject *out = f->out ? args[f->arrays + (f->shared ? 2 : 0)] : NULL;
    if (out == NULL || out == Py_None) {
        out = km_outputs(f, -1, o, km_pool_of(module, slot));
        if (out == NULL) return NULL;
    } else {
        if (!km_out(f, out, -1, args, o)) Py_RETURN_NONE;
        Py_INCREF(out);
    }
    if (zero)
        km_one(f->zero)(a, s, o);
    else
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

/* The seed's pose function (outputs p (3,), R (3, 3), J) with its parameters q, tcp and
   out (NULL: not given): the result when tcp is None and out one of "pR", "T", "x" (its
   default), "p", "R", else None. */
static PyObject *km_pose(const km_function *f, PyObject *const *args, PyObject *module,
                         int slot) {
    double q[KM_NQ], p[3], R[9], s[KM_MAX_SHARED] = {0.0, 0.0, 0.0, 0.0};
    const double *a[1] = {q};
    double *o[3] = {p, R, NULL}, *data[3];
    Py_ssize_t len = 1;
    if (args[0] == NULL || !km_vector(args[0], q, KM_NQ) || (args[1] != NULL && args[1] != Py_None))
        Py_RETURN_NONE;
    if (args[2] != NULL && !PyUnicode_CheckExact(args[2])) Py_RETURN_NONE;
    const char *out = args[2] == NULL ? "x" : PyUnicode_AsUTF8AndSize(args[2], &len);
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
    PyObject *result = km_result(km_pool_of(module, slot), dims, n, data);
    if (result == NULL) return NULL;
    if (kind == 'B' || kind == 'p') o[0] = data[0];
    if (kind == 'B') o[1] = data[1];
    if (kind == 'R') o[1] = data[0];
    o[2] = data[n - 1];
    km_one(f)(a, s, o);
    double *d = data[0];
    if (kind == 'x') {
        memcpy(d, p, sizeof p);
        if (!km_quaternion(R, d + 3)) {
            Py_DECREF(result);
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
    return result;
}

#endif /* KM_POSE */

/* == the public functions: C functions with the Python module's signature == */

#define KM_MAX_PARAMS 8

/* A public function: what it computes, how (`pose`: km_pose, the seed's pose function;
   else km_call), and its parameters' names in order (and `interned`, the same as interned
   str, made at its first call: a keyword of a call in Python code is an interned str, so
   it is found by its address); `slot`, its pool of kept results in the module's state
   (0 .. KM_ENTRIES - 1). */
typedef struct {
    const km_function *f;
    int pose;
    int params;
    const char *const *names;
    PyObject **interned;
    int slot;
} km_entry;

/* The index of parameter `key` of `e` when it is not one of the interned names (or they
   are not made yet), or -1. */
static int km_param_named(const km_entry *e, PyObject *key) {
    if (e->interned[0] == NULL) {
        for (int j = 0; j < e->params; j++)
            if ((e->interned[j] = PyUnicode_InternFromString(e->names[j])) == NULL) {
                PyErr_Clear();
                while (j > 0) Py_CLEAR(e->interned[--j]);
                break;
            }
        for (int j = 0; j < e->params; j++)
            if (key == e->interned[j]) return j;
    }
    for (int j = 0; j < e->params; j++)
        if (PyUnicode_CompareWithASCIIString(key, e->names[j]) == 0) return j;
    return -1;
}

/* The index of parameter `key` of `e`, or -1: by its address first. */
KM_INLINE int km_param(const km_entry *e, PyObject *key) {
    for (int j = 0; j < e->params; j++)
        if (key == e->interned[j]) return j;
    return km_param_named(e, key);
}

/* The module's state: the wrapper's Python function of each public name (`_bind`), called
   for arguments not in the fast form (they check and convert them, with the Python
   module's errors, then call the strict entry `_<name>`). */
typedef struct {
    PyObject *fallbacks; /* dict: name -> function */
    km_pool pools[KM_ENTRIES]; /* each public function's kept results (km_entry.slot) */
} km_state;

static km_pool *km_pool_of(PyObject *module, int slot) {
    return ((km_state *)PyModule_GetState(module))->pools + slot;
}

static int km_traverse(PyObject *module, visitproc visit, void *arg) {
    km_state *state = (km_state *)PyModule_GetState(module);
    if (state == NULL) return 0;
    Py_VISIT(state->fallbacks);
    for (int e = 0; e < KM_ENTRIES; e++)
        for (int j = 0; j < KM_POOL; j++) Py_VISIT(state->pools[e].kept[j]);
    return 0;
}

static int km_clear(PyObject *module) {
    km_state *state = (km_state *)PyModule_GetState(module);
    if (state == NULL) return 0;
    Py_CLEAR(state->fallbacks);
    for (int e = 0; e < KM_ENTRIES; e++)
        for (int j = 0; j < KM_POOL; j++) Py_CLEAR(state->pools[e].kept[j]);
    return 0;
}

static void km_free(void *module) { km_clear((PyObject *)module); }

/* `_bind(name, fallback)`: keep the wrapper's function of `name`; return the public one. */
static PyObject *km_bind(PyObject *module, PyObject *const *args, Py_ssize_t nargs) {
    km_state *state = (km_state *)PyModule_GetState(module);
    if (nargs != 2 || !PyUnicode_Check(args[0]) || state == NULL) {
        PyErr_SetString(PyExc_TypeError, "_bind(name, function)");
        return NULL;
    }
    if (state->fallbacks == NULL && (state->fallbacks = PyDict_New()) == NULL) return NULL;
    if (PyDict_SetItem(state->fallbacks, args[0], args[1]) < 0) return NULL;
    return PyObject_GetAttr(module, args[0]);
}

/* The wrapper's function `name` (bound by `_bind`) called with the same arguments. */
static PyObject *km_call_fallback(PyObject *module, const char *name, PyObject *const *args,
                                  Py_ssize_t nargs, PyObject *kwnames) {
    km_state *state = (km_state *)PyModule_GetState(module);
    PyObject *function = state == NULL || state->fallbacks == NULL
                             ? NULL
                             : PyDict_GetItemString(state->fallbacks, name);
    if (function == NULL) {
        PyErr_Format(PyExc_RuntimeError, "%s: load this extension through its module", name);
        return NULL;
    }
    PyObject *tuple = PyTuple_New(nargs), *keywords = NULL, *result = NULL;
    if (tuple == NULL) return NULL;
    for (Py_ssize_t i = 0; i < nargs; i++) {
        Py_INCREF(args[i]);
        PyTuple_SetItem(tuple, i, args[i]);
    }
    Py_ssize_t nkw = kwnames == NULL ? 0 : PyTuple_Size(kwnames);
    if (nkw > 0) {
        keywords = PyDict_New();
        for (Py_ssize_t k = 0; keywords != NULL && k < nkw; k++)
            if (PyDict_SetItem(keywords, PyTuple_GetItem(kwnames, k), args[nargs + k]) < 0)
                Py_CLEAR(keywords);
        if (keywords == NULL) goto done;
    }
    result = PyObject_Call(function, tuple, keywords);
done:
    Py_DECREF(tuple);
    Py_XDECREF(keywords);
    return result;
}

/* The wrapper's function of `e` called with the same arguments. */
static PyObject *km_fallback(PyObject *module, const km_entry *e, PyObject *const *args,
                             Py_ssize_t nargs, PyObject *kwnames) {
    return km_call_fallback(module, e->f->name, args, nargs, kwnames);
}

#ifdef KM_POSE
#define KM_RUN(e, params, module) \
    ((e)->pose ? km_pose((e)->f, params, module, (e)->slot) : km_call((e)->f, params, module, (e)->slot))
#else
#define KM_RUN(e, params, module) km_call((e)->f, params, module, (e)->slot)
#endif

/* A call of `e` (METH_FASTCALL | METH_KEYWORDS): its parameters by position or name, then
   its runner; arguments it does not take in the fast form go to the wrapper's function
   (`strict`: a TypeError instead, for the wrapper's own call after its conversions).
   Inlined into the public entry point of `e` (a constant there); km_dispatch_any, the
   strict one's, is the same for any `e`. */
KM_INLINE PyObject *km_dispatch(PyObject *module, const km_entry *e, int strict,
                                PyObject *const *args, Py_ssize_t nargs, PyObject *kwnames) {
    PyObject *params[KM_MAX_PARAMS] = {NULL};
    int fast = nargs <= e->params;
    for (Py_ssize_t i = 0; fast && i < nargs; i++) params[i] = args[i];
    const Py_ssize_t nkw = kwnames == NULL ? 0 : Py_SIZE(kwnames);
    for (Py_ssize_t k = 0; fast && k < nkw; k++) {
        const int j = km_param(e, PyTuple_GetItem(kwnames, k));
        if (j < 0 || params[j] != NULL)
            fast = 0;
        else
            params[j] = args[nargs + k];
    }
    if (fast) {
        PyObject *result = KM_RUN(e, params, module);
        if (result != Py_None) return result; /* the outputs, or NULL on an error */
        Py_DECREF(result);
    }
    if (strict) {
        PyErr_Format(PyExc_TypeError, "_%s: arguments not in the compiled function's form",
                     e->f->name);
        return NULL;
    }
    return km_fallback(module, e, args, nargs, kwnames);
}

static PyObject *km_dispatch_any(PyObject *module, const km_entry *e, int strict,
                                 PyObject *const *args, Py_ssize_t nargs, PyObject *kwnames) {
    return km_dispatch(module, e, strict, args, nargs, kwnames);
}
