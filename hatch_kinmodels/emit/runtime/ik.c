/* Analytic inverse kinematics of 6R chains in C: the subproblems and classes of ik.py,
   operation for operation (emit/runtime: c_helper; pasted after extension.c's runtime into
   the extension of a module with "ik").

   The extension defines the chain's constants (KM_IK_H: the six unit axes, KM_IK_P: the
   seven offsets, KM_IK_R: the tip's rotation, row-major, KM_IK_REF/LO/HI: references and
   limits), KM_IK_SOLVE, the class's solver, and KM_IK_USE_<class> (only its solver and
   what it uses are compiled); py_ik below is the module's `ik`:

   - _c.ik(T, q_near, limits, strict): T a C-contiguous native float64 ndarray (4, 4) or
     (N, 4, 4), q_near None or such an array (6,) (or (N, 6) for a batch), in the solver's
     order, limits
     a bool. One pose: a new (K, 6) array; a batch: (solutions (N, 8, 6) NaN-padded,
     counts (N,) intp). Arguments in another form return None (strict = 0: the wrapper
     converts them and calls again) or raise ValueError (strict = 1); a pose that holds
     NaN or is no rigid transform raises ValueError, as the Python solver does. */

/* == section includes: nothing beyond extension.c's == */

/* == section stand-ins: not pasted, each extension defines its own == */
#include <Python.h>
#include <numpy/arrayobject.h>
#include <math.h>
#include <string.h>
#define KM_NJ 6
static const double KM_IK_H[6][3] = {{0, 0, 1}, {0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 1}};
static const double KM_IK_P[7][3] = {{0}};
static const double KM_IK_R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
static const double KM_IK_REF[6] = {0};
static const double KM_IK_LO[6] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY};
static const double KM_IK_HI[6] = {INFINITY, INFINITY, INFINITY, INFINITY, INFINITY, INFINITY};
static const int KM_IK_SLIDE[6] = {0, 0, 0, 0, 0, 0};
#define KM_IK_SOLVE km_ik_sw_parallel
#define KM_IK_USE_sw_prismatic
#define KM_IK_USE_sw_parallel
#define KM_IK_USE_sw_intersecting
#define KM_IK_USE_three_parallel

/* == section runtime: pasted after the extension's constants == */
#define KM_IK_MAX 8
#define KM_IK_TOL 1e-9
#define KM_IK_EPS 1e-10
#define KM_IK_PI 3.141592653589793
#define KM_IK_TWO_PI 6.283185307179586

/* A candidate: its angles and the rotations the solver made of them (bit k of `have`:
   R[k] is rot(h_k, t[k]), as km_rotm gives it), so the check reuses them. */
typedef struct {
    double t[6];
    double R[6][9];
    unsigned have;
} km_cand;

static inline double km_dot(const double *a, const double *b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void km_cross(const double *a, const double *b, double *o) {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static inline void km_rotm(const double *k, double t, double *m) {
    const double c = cos(t), s = sin(t), v = 1.0 - c, x = k[0], y = k[1], z = k[2];
    m[0] = c + x * x * v, m[1] = x * y * v - z * s, m[2] = x * z * v + y * s;
    m[3] = x * y * v + z * s, m[4] = c + y * y * v, m[5] = y * z * v - x * s;
    m[6] = x * z * v - y * s, m[7] = y * z * v + x * s, m[8] = c + z * z * v;
}

static inline void km_mv(const double *m, const double *v, double *o) {
    o[0] = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
    o[1] = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
    o[2] = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
}

static inline void km_mtv(const double *m, const double *v, double *o) {
    o[0] = m[0] * v[0] + m[3] * v[1] + m[6] * v[2];
    o[1] = m[1] * v[0] + m[4] * v[1] + m[7] * v[2];
    o[2] = m[2] * v[0] + m[5] * v[1] + m[8] * v[2];
}

static inline void km_mm(const double *a, const double *b, double *o) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            o[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

static inline void km_tr(const double *a, double *o) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) o[3 * i + j] = a[3 * j + i];
}

static inline double km_sp1(const double *k, const double *p, const double *q, double free) {
    double pp[3], qp[3], c[3];
    const double kp = km_dot(k, p), kq = km_dot(k, q);
    for (int i = 0; i < 3; i++) pp[i] = p[i] - kp * k[i], qp[i] = q[i] - kq * k[i];
    km_cross(pp, qp, c);
    const double y = km_dot(k, c), x = km_dot(pp, qp);
    if (fabs(x) + fabs(y) <= KM_IK_EPS * KM_IK_EPS) return free;
    return atan2(y, x);
}

static inline int km_trig(double a, double b, double c, double free, double *t) {
    const double r = hypot(a, b);
    if (r <= KM_IK_EPS) {
        if (fabs(c) > KM_IK_EPS) return 0;
        t[0] = free;
        return 1;
    }
    const double ratio = c / r;
    if (fabs(ratio) > 1.0 + KM_IK_EPS) return 0;
    const double phi = atan2(b, a);
    if (fabs(ratio) >= 1.0 - 1e-14) {
        t[0] = ratio > 0 ? phi : phi + KM_IK_PI;
        return 1;
    }
    const double delta = acos(ratio);
    t[0] = phi + delta, t[1] = phi - delta;
    return 2;
}

static inline int km_sp4(const double *h, const double *k, const double *p, double d, double free,
                  double *t) {
    double pp[3], kxp[3];
    const double kp = km_dot(k, p);
    for (int i = 0; i < 3; i++) pp[i] = p[i] - kp * k[i];
    km_cross(k, p, kxp);
    return km_trig(km_dot(h, pp), km_dot(h, kxp), d - km_dot(h, k) * kp, free, t);
}

static inline int km_sp3(const double *k, const double *p, const double *q, double d, double *t) {
    return km_sp4(q, k, p, 0.5 * (km_dot(p, p) + km_dot(q, q) - d * d), 0.0, t);
}

#if defined(KM_IK_USE_sw_parallel) || defined(KM_IK_USE_sw_intersecting) || \
    defined(KM_IK_USE_sw_prismatic)
static inline int km_sp2(const double *k1, const double *p1, const double *k2, const double *p2,
                  double free, double *t1, double *t2) {
    const double c12 = km_dot(k1, k2), a1 = km_dot(k1, p1), a2 = km_dot(k2, p2);
    const double det = 1.0 - c12 * c12;
    const double x = (a1 - c12 * a2) / det, y = (a2 - c12 * a1) / det;
    double base[3], n[3], v[3];
    for (int i = 0; i < 3; i++) base[i] = x * k1[i] + y * k2[i];
    km_cross(k1, k2, n);
    const double size = 0.5 * (km_dot(p1, p1) + km_dot(p2, p2));
    const double gap = size - km_dot(base, base);
    if (gap < -KM_IK_EPS * (1.0 + size)) return 0;
    double zs[2] = {0.0, 0.0};
    int count = 1;
    if (gap > 1e-14 * size) {
        zs[0] = sqrt(gap / km_dot(n, n)), zs[1] = -zs[0];
        count = 2;
    }
    for (int j = 0; j < count; j++) {
        for (int i = 0; i < 3; i++) v[i] = base[i] + zs[j] * n[i];
        t1[j] = km_sp1(k1, p1, v, free);
        t2[j] = km_sp1(k2, p2, v, 0.0);
    }
    return count;
}

#endif

static inline void km_unit_normal(const double *k, double *o) {
    const double a[3] = {fabs(k[0]) < 0.9 ? 1.0 : 0.0, fabs(k[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    km_cross(k, a, o);
    const double s = sqrt(km_dot(o, o));
    o[0] /= s, o[1] /= s, o[2] /= s;
}

/* The elbow at t3: R3 = rot(h3, t3) and v = p23 + R3 p34 (joint 3 to the wrist or joint 4). */
static inline void km_ik_elbow(double t3, double *R3, double *v) {
    km_rotm(KM_IK_H[2], t3, R3);
    km_mv(R3, KM_IK_P[3], v);
    for (int k = 0; k < 3; k++) v[k] += KM_IK_P[2][k];
}

#if defined(KM_IK_USE_sw_parallel) || defined(KM_IK_USE_sw_intersecting) || \
    defined(KM_IK_USE_sw_prismatic)
/* The wrist (t4, t5, t6) of each arm solution t[0..2] with R03: appended to out. */
static int km_ik_wrist(const double *R03, const double *R06, const double *hint,
                       const double *arm, const double *const *R123, km_cand *out, int count) {
    double M[9], R03t[9], target[3], x[3], t4[2], t5[2];
    km_tr(R03, R03t);
    km_mm(R03t, R06, M);
    km_mv(M, KM_IK_H[5], target);
    km_unit_normal(KM_IK_H[5], x);
    const int k = km_sp2(KM_IK_H[3], target, KM_IK_H[4], KM_IK_H[5], -hint[3], t4, t5);
    for (int j = 0; j < k && count < 2 * KM_IK_MAX; j++) {
        double R4[9], R5[9], R45[9], R45t[9], N[9], Nx[3];
        km_rotm(KM_IK_H[3], -t4[j], R4);
        km_rotm(KM_IK_H[4], t5[j], R5);
        km_mm(R4, R5, R45);
        km_tr(R45, R45t);
        km_mm(R45t, M, N);
        km_mv(N, x, Nx);
        km_cand *o = &out[count++];
        o->t[0] = arm[0], o->t[1] = arm[1], o->t[2] = arm[2], o->t[3] = -t4[j], o->t[4] = t5[j];
        o->t[5] = km_sp1(KM_IK_H[5], x, Nx, 0.0);
        for (int r = 0; r < 3; r++) memcpy(o->R[r], R123[r], sizeof o->R[r]);
        memcpy(o->R[3], R4, sizeof R4);
        memcpy(o->R[4], R5, sizeof R5);
        o->have = 0x1f;
    }
    return count;
}

#endif

#if defined(KM_IK_USE_sw_parallel) || defined(KM_IK_USE_sw_intersecting)
/* The arm (t1, t2, t3) = arm with R1 and R3 its first and third rotations, and each of its
   wrists: appended to out. */
static int km_ik_arm(const double *arm, const double *R1, const double *R3, const double *R06,
                     const double *hint, km_cand *out, int count) {
    double R2[9], R12[9], R03[9];
    km_rotm(KM_IK_H[1], arm[1], R2);
    km_mm(R1, R2, R12);
    km_mm(R12, R3, R03);
    const double *R123[3] = {R1, R2, R3};
    return km_ik_wrist(R03, R06, hint, arm, R123, out, count);
}

#endif

static inline void km_sub3(const double *a, const double *b, double *o) {
    o[0] = a[0] - b[0], o[1] = a[1] - b[1], o[2] = a[2] - b[2];
}

#if defined(KM_IK_USE_sw_parallel)
/* Spherical wrist, axes 2 and 3 parallel: SP4 (t1), SP3 (t3), SP1 (t2), the wrist. */
static int km_ik_sw_parallel(const double *R06, const double *w, const double *hint,
                             km_cand *out) {
    const double *h1 = KM_IK_H[0], *h2 = KM_IK_H[1], *h3 = KM_IK_H[2];
    const double *p12 = KM_IK_P[1], *p23 = KM_IK_P[2], *p34 = KM_IK_P[3];
    double w1[3], s[3], m23[3], a[2];
    km_sub3(w, KM_IK_P[0], w1);
    for (int i = 0; i < 3; i++) s[i] = p12[i] + p23[i] + p34[i], m23[i] = -p23[i];
    int count = 0;
    const int n1 = km_sp4(h2, h1, w1, km_dot(h2, s), -hint[0], a);
    for (int i = 0; i < n1; i++) {
        double R1[9], g[3], t3[2], arm[3];
        arm[0] = -a[i];
        km_rotm(h1, arm[0], R1);
        km_mtv(R1, w1, g);
        km_sub3(g, p12, g);
        const int n3 = km_sp3(h3, p34, m23, sqrt(km_dot(g, g)), t3);
        for (int j = 0; j < n3; j++) {
            double R3[9], v[3];
            arm[2] = t3[j];
            km_ik_elbow(t3[j], R3, v);
            arm[1] = km_sp1(h2, v, g, 0.0);
            count = km_ik_arm(arm, R1, R3, R06, hint, out, count);
        }
    }
    return count;
}

#endif

#if defined(KM_IK_USE_sw_intersecting)
/* Spherical wrist, axes 1 and 2 intersecting: SP3 (t3), SP2 (t1, t2), the wrist. */
static int km_ik_sw_intersecting(const double *R06, const double *w, const double *hint,
                                 km_cand *out) {
    const double *h1 = KM_IK_H[0], *h2 = KM_IK_H[1], *h3 = KM_IK_H[2];
    const double *p23 = KM_IK_P[2], *p34 = KM_IK_P[3];
    double w1[3], m23[3], t3[2];
    km_sub3(w, KM_IK_P[0], w1);
    for (int i = 0; i < 3; i++) m23[i] = -p23[i];
    int count = 0;
    const int n3 = km_sp3(h3, p34, m23, sqrt(km_dot(w1, w1)), t3);
    for (int j = 0; j < n3; j++) {
        double R3[9], v[3], a[2], t2[2];
        km_ik_elbow(t3[j], R3, v);
        const int n12 = km_sp2(h1, w1, h2, v, -hint[0], a, t2);
        for (int i = 0; i < n12; i++) {
            double R1[9], arm[3] = {-a[i], t2[i], t3[j]};
            km_rotm(h1, arm[0], R1);
            count = km_ik_arm(arm, R1, R3, R06, hint, out, count);
        }
    }
    return count;
}

#endif

#if defined(KM_IK_USE_sw_prismatic)
/* Spherical wrist, axes 1 and 2 intersecting, joint 3 prismatic (Stanford arm): the slide
   from the distance to the shoulder (a quadratic), SP2 (t1, t2), the wrist. */
static int km_ik_sw_prismatic(const double *R06, const double *w, const double *hint,
                              km_cand *out) {
    const double *h1 = KM_IK_H[0], *h2 = KM_IK_H[1], *h3 = KM_IK_H[2];
    static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double u[3], w1[3], ds[2];
    for (int i = 0; i < 3; i++) u[i] = KM_IK_P[2][i] + KM_IK_P[3][i];
    km_sub3(w, KM_IK_P[0], w1);
    const double b = km_dot(h3, u), c = km_dot(u, u) - km_dot(w1, w1), disc = b * b - c;
    if (disc < -KM_IK_EPS * (1.0 + km_dot(w1, w1))) return 0;
    const double root = sqrt(fmax(disc, 0.0));
    int nd = 1, count = 0;
    ds[0] = -b;
    if (root > 1e-14 * (1.0 + fabs(b))) ds[0] = -b + root, ds[1] = -b - root, nd = 2;
    for (int j = 0; j < nd; j++) {
        double v[3], a[2], t2[2];
        for (int i = 0; i < 3; i++) v[i] = u[i] + ds[j] * h3[i];
        const int n12 = km_sp2(h1, w1, h2, v, -hint[0], a, t2);
        for (int i = 0; i < n12; i++) {
            double R1[9], R2[9], R03[9], arm[3] = {-a[i], t2[i], ds[j]};
            km_rotm(h1, arm[0], R1);
            km_rotm(h2, arm[1], R2);
            km_mm(R1, R2, R03);
            const double *R123[3] = {R1, R2, eye};
            count = km_ik_wrist(R03, R06, hint, arm, R123, out, count);
        }
    }
    return count;
}

#endif

#if defined(KM_IK_USE_three_parallel)
/* Axes 2, 3, 4 parallel and axes 5, 6 intersecting (UR). */
static int km_ik_three_parallel(const double *R06, const double *e, const double *hint,
                                km_cand *out) {
    const double *h1 = KM_IK_H[0], *h2 = KM_IK_H[1], *h3 = KM_IK_H[2], *h5 = KM_IK_H[4];
    const double *h6 = KM_IK_H[5], *p12 = KM_IK_P[1], *p23 = KM_IK_P[2], *p34 = KM_IK_P[3];
    const double *p45 = KM_IK_P[4];
    const double s3 = km_dot(h2, h3), s4 = km_dot(h2, KM_IK_H[3]);
    double e1[3], s[3], m23[3], x[3], a[2];
    km_sub3(e, KM_IK_P[0], e1);
    for (int i = 0; i < 3; i++) s[i] = p12[i] + p23[i] + p34[i] + p45[i], m23[i] = -p23[i];
    km_unit_normal(h2, x);
    int count = 0;
    const int n1 = km_sp4(h2, h1, e1, km_dot(h2, s), -hint[0], a);
    for (int i = 0; i < n1; i++) {
        double R1[9], R1t[9], M[9], Mh6[3], t5[2];
        const double t1 = -a[i];
        km_rotm(h1, t1, R1);
        km_tr(R1, R1t);
        km_mm(R1t, R06, M);
        km_mv(M, h6, Mh6);
        const int n5 = km_sp4(h2, h5, h6, km_dot(h2, Mh6), 0.0, t5);
        for (int j = 0; j < n5; j++) {
            double R5[9], R6[9], R56[9], R56t[9], N[9], Mth2[3], R5th2[3], Nx[3], g[3], Np[3];
            double t3[2];
            km_rotm(h5, t5[j], R5);
            km_mtv(M, h2, Mth2);
            km_mtv(R5, h2, R5th2);
            const double t6 = km_sp1(h6, Mth2, R5th2, hint[5]);
            km_rotm(h6, t6, R6);
            km_mm(R5, R6, R56);
            km_tr(R56, R56t);
            km_mm(M, R56t, N);
            km_mv(N, x, Nx);
            const double total = km_sp1(h2, x, Nx, 0.0);
            km_mtv(R1, e1, g);
            km_mv(N, p45, Np);
            for (int k = 0; k < 3; k++) g[k] = g[k] - p12[k] - Np[k];
            const int n3 = km_sp3(h3, p34, m23, sqrt(km_dot(g, g)), t3);
            for (int k = 0; k < n3 && count < 2 * KM_IK_MAX; k++) {
                double R3[9], v[3];
                km_ik_elbow(t3[k], R3, v);
                const double t2 = km_sp1(h2, v, g, 0.0);
                km_cand *o = &out[count++];
                o->t[0] = t1, o->t[1] = t2, o->t[2] = t3[k];
                o->t[3] = (total - t2 - s3 * t3[k]) * s4, o->t[4] = t5[j], o->t[5] = t6;
                memcpy(o->R[0], R1, sizeof R1);
                memcpy(o->R[2], R3, sizeof R3);
                memcpy(o->R[4], R5, sizeof R5);
                memcpy(o->R[5], R6, sizeof R6);
                o->have = 0x35;
            }
        }
    }
    return count;
}

#endif

/* (R, p) of the tip at the candidate's angles, as ik.py's _ik_pose (the rotations the
   solver made are the ones km_rotm would make again). */
static void km_ik_pose(const km_cand *c, double *R, double *p) {
    double A[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, B[9], r[9], v[3];
    p[0] = KM_IK_P[0][0], p[1] = KM_IK_P[0][1], p[2] = KM_IK_P[0][2];
    for (int k = 0; k < 6; k++) {
        if (KM_IK_SLIDE[k]) { /* a prismatic joint slides along its axis */
            const double d[3] = {c->t[k] * KM_IK_H[k][0], c->t[k] * KM_IK_H[k][1],
                                 c->t[k] * KM_IK_H[k][2]};
            km_mv(A, d, v);
            p[0] += v[0], p[1] += v[1], p[2] += v[2];
            km_mv(A, KM_IK_P[k + 1], v);
            p[0] += v[0], p[1] += v[1], p[2] += v[2];
            continue;
        }
        if (c->have & (1u << k))
            memcpy(r, c->R[k], sizeof r);
        else
            km_rotm(KM_IK_H[k], c->t[k], r);
        km_mm(A, r, B);
        memcpy(A, B, sizeof A);
        km_mv(A, KM_IK_P[k + 1], v);
        p[0] += v[0], p[1] += v[1], p[2] += v[2];
    }
    km_mm(A, KM_IK_R, R);
}

static inline double km_wrap(double x) {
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
            off = fmax(off, fabs(d - (i == j)));
        }
    const double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                       T[2] * (T[4] * T[9] - T[5] * T[8]);
    if (off > 1e-6 || det <= 0.0 || T[12] != 0.0 || T[13] != 0.0 || T[14] != 0.0 ||
        T[15] != 1.0) {
        PyErr_SetString(PyExc_ValueError,
                        "T is not a pose: its upper-left 3x3 must be a rotation (orthonormal, "
                        "det +1) and its last row 0 0 0 1");
        return -1;
    }
    return 0;
}

/* Every solution of the checked pose T into out (at most KM_IK_MAX): their count. */
static int km_ik_one(const double *T, const double *near, int limits, double (*out)[6]) {
    const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
    const double p[3] = {T[3], T[7], T[11]};
    double Rt[9], R06[9], w[3], hint[6] = {0, 0, 0, 0, 0, 0};
    km_cand cand[2 * KM_IK_MAX];
    km_tr(KM_IK_R, Rt);
    km_mm(R, Rt, R06);
    km_mv(R06, KM_IK_P[6], w);
    km_sub3(p, w, w);
    if (near != NULL)
        for (int k = 0; k < 6; k++) hint[k] = near[k] - KM_IK_REF[k];
    const int n = KM_IK_SOLVE(R06, w, hint, cand);
    int count = 0;
    for (int c = 0; c < n; c++) {
        double Rk[9], pk[3], q[6], err = 0.0;
        km_ik_pose(&cand[c], Rk, pk);
        for (int i = 0; i < 9; i++) err = fmax(err, fabs(Rk[i] - R[i]));
        for (int i = 0; i < 3; i++) err = fmax(err, fabs(pk[i] - p[i]));
        if (!(err <= KM_IK_TOL)) continue;
        int keep = 1;
        for (int k = 0; k < 6 && keep; k++) {
            double v = cand[c].t[k] + KM_IK_REF[k];
            if (KM_IK_SLIDE[k]) {
                if (limits && !(v >= KM_IK_LO[k] - 1e-12 && v <= KM_IK_HI[k] + 1e-12)) keep = 0;
                q[k] = v;
                continue;
            }
            v = km_wrap(v);
            if (limits) {
                const double lo = KM_IK_LO[k], hi = KM_IK_HI[k];
                if (v > hi + 1e-12) v -= KM_IK_TWO_PI * ceil((v - hi - 1e-12) / KM_IK_TWO_PI);
                if (v < lo - 1e-12) v += KM_IK_TWO_PI * ceil((lo - 1e-12 - v) / KM_IK_TWO_PI);
                if (v > hi + 1e-12) keep = 0;
            }
            q[k] = v;
        }
        for (int o = 0; o < count && keep; o++) {
            double gap = 0.0;
            for (int k = 0; k < 6; k++) gap = fmax(gap, fabs(q[k] - out[o][k]));
            if (gap <= 1e-9) keep = 0;
        }
        if (keep && count < KM_IK_MAX) memcpy(out[count++], q, sizeof q);
    }
    if (near != NULL) { /* stable insertion sort by squared distance to near */
        double key[KM_IK_MAX];
        for (int o = 0; o < count; o++) {
            key[o] = 0.0;
            for (int k = 0; k < 6; k++) key[o] += (out[o][k] - near[k]) * (out[o][k] - near[k]);
        }
        for (int i = 1; i < count; i++)
            for (int j = i; j > 0 && key[j - 1] > key[j]; j--) {
                double row[6], kk = key[j];
                memcpy(row, out[j], sizeof row);
                memcpy(out[j], out[j - 1], sizeof row);
                memcpy(out[j - 1], row, sizeof row);
                key[j] = key[j - 1], key[j - 1] = kk;
            }
    }
    return count;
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
    static const npy_intp pose[2] = {4, 4}, joints[1] = {6};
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
            return km_ik_refuse(strict, "q_near must hold 6 finite joint values per pose");
        const double *v = PyArray_DATA((PyArrayObject *)near);
        for (npy_intp i = 0; i < (each ? n : 1) * 6; i++)
            if (!isfinite(v[i])) return km_ik_refuse(1, "q_near must hold finite joint values");
    }
    const double *t = PyArray_DATA((PyArrayObject *)T);
    const double *q = near == Py_None ? NULL : PyArray_DATA((PyArrayObject *)near);
    double out[KM_IK_MAX][6];
    if (!batch) {
        if (km_ik_check(t) < 0) return NULL;
        const int count = km_ik_one(t, q, limits, out);
        npy_intp dims[2] = {count, 6};
        PyObject *result = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
        if (result != NULL && count)
            memcpy(PyArray_DATA((PyArrayObject *)result), out, (size_t)count * sizeof out[0]);
        return result;
    }
    for (npy_intp i = 0; i < n; i++)
        if (km_ik_check(t + 16 * i) < 0) return NULL;
    npy_intp dims[3] = {n, KM_IK_MAX, 6};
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
    for (npy_intp i = 0; i < n; i++) {
        double (*rows)[6] = (double (*)[6])(s + i * KM_IK_MAX * 6);
        const int count = km_ik_one(t + 16 * i, q == NULL ? NULL : q + (each ? i * 6 : 0),
                                    limits, rows);
        for (int k = count * 6; k < KM_IK_MAX * 6; k++) s[i * KM_IK_MAX * 6 + k] = NAN;
        c[i] = count;
    }
    Py_END_ALLOW_THREADS;
    PyObject *pair = PyTuple_Pack(2, solutions, counts);
    Py_DECREF(solutions);
    Py_DECREF(counts);
    return pair;
}
