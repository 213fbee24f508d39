/* sph_kernel.h: smoothing kernels as const descriptors, looked up by name,
 * and their inline evaluation for the hot loops (docs/physics.md section 3).
 *
 * A 1D kernel is W(x, h) = (sigma / h) w(q), q = |x| / h, with compact
 * support q < support.  Its derivatives follow from w and dw/dq:
 *   dW/dx = sign(x) (sigma / h^2) w'(q),
 *   dW/dh = -(sigma / h^2) (w(q) + q w'(q)).
 *
 * The descriptor's `eval` is an out-of-line function (for tests and tools);
 * the density and force loops call sph_kernel_w() / sph_kernel_dw() instead,
 * which the compiler inlines: a switch on the descriptor's id picks the
 * kernel.  The switch has no default, so a kernel id without its case is a
 * compile error (-Wswitch with -Werror).  A new kernel adds an id, an inline
 * evaluation below, its case and its descriptor in sph_kernel.c.
 */
#ifndef SPH_KERNEL_H
#define SPH_KERNEL_H

#include "sph_error.h"

/* For the small functions of the pair loops (the kernels among them),
 * which GCC would otherwise call rather than inline (at a cost of 10-20%,
 * measured). */
#ifdef __GNUC__
#define SPH_INLINE __attribute__((always_inline)) static inline
#else
#define SPH_INLINE static inline
#endif

/* For the functions that hold the loops over lanes of particles (the
 * density and force walks): compiled three times, for AVX-512
 * (x86-64-v4), AVX2 (v3) and any x86-64, and the widest the machine has
 * picked when the library loads (GCC's function multiversioning), so that
 * the loops vectorise to the machine's vectors in a build that runs
 * anywhere.  Every version gives the same results: the same IEEE
 * operations in the same order, none contracted into a fused multiply-add
 * (-ffp-contract=off in the Makefile and sphpy/_build.py). */
#ifdef SPH_VECTOR_CLONES
/* given (-DSPH_VECTOR_CLONES= builds one version, for the tests) */
#elif defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__gnu_linux__)
#define SPH_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define SPH_VECTOR_DISPATCH /* the clones above, one picked at load */
#else
#define SPH_VECTOR_CLONES
#endif

/* Which version of the walks this build runs on this machine, for the
 * benchmarks' records: "x86-64-v4", "x86-64-v3" or "x86-64" as the
 * dispatch picks it, or the one version a build without the clones has
 * ("x86-64-v3 (one version)" for -march=x86-64-v3, "one version" off x86). */
const char *sph_walks_version(void);

typedef enum {
  SPH_KERNEL_CUBIC_SPLINE,
  SPH_KERNEL_QUARTIC,
  SPH_KERNEL_QUINTIC,
  SPH_KERNEL_WENDLAND_C2,
  SPH_KERNEL_WENDLAND_C4,
  SPH_KERNEL_WENDLAND_C6
} sph_kernel_id;

typedef struct {
  const char *name;
  const char *doc;
  sph_kernel_id id;
  double support; /* R, in units of h */
  double sigma;   /* 1D normalisation */
  /* w(q) and dw/dq at one q, both at once. */
  void (*eval)(double q, double *w, double *dw);
} sph_kernel_type;

extern const sph_kernel_type sph_kernel_cubic_spline, sph_kernel_quartic,
    sph_kernel_quintic, sph_kernel_wendland_c2, sph_kernel_wendland_c4,
    sph_kernel_wendland_c6;

/* NULL-terminated list of every kernel. */
extern const sph_kernel_type *const sph_kernels[];

/* The kernel called `name`, or NULL. */
const sph_kernel_type *sph_kernel_lookup(const char *name);

/* w, w', w'' of kernel `name` at q, for tests and tools (GSL_EINVAL for an
 * unknown name). */
int sph_kernel_eval(const char *name, double q, double *w, double *dw,
                    double *d2w);

/* The lattice sum 1 + b = (sigma / s) sum_k w(|k| / s) over all integers
 * k, s = h / dx (docs/physics.md section 18.1). */
double sph_kernel_lattice_sum(const sph_kernel_type *K, double s);

/* The root s of s (1 + b(s)) = eta: h / dx of a uniform lattice after the
 * h solve.  GSL_EINVAL (recorded) if eta <= sigma w(0) (no root). */
int sph_kernel_lattice_ratio(const sph_kernel_type *K, double eta, double *s,
                             sph_error_record *err);

/* The two, by kernel name, for the bindings (NaN / GSL_EINVAL for an
 * unknown name). */
double sph_lattice_sum(const char *name, double s);
int sph_lattice_ratio(const char *name, double eta, double *s);

/* The M4 cubic spline (Monaghan 1992): w, w', w'' in polynomial form,
 * each piece evaluated and the one of q's interval selected, so that a loop
 * over particles vectorises (a branch-free form, s = max(2 - q, 0),
 * t = max(1 - q, 0), w = s^3/4 - t^3, is less accurate near q = 0). */
SPH_INLINE void sph_cubic_spline_w(double q, double *w, double *dw,
                                      double *d2w) {
  const double s = 2.0 - q;
  const int inner = q < 1.0, outer = q < 2.0;
  *w = inner ? 1.0 - 1.5 * q * q + 0.75 * q * q * q
             : outer ? 0.25 * s * s * s : 0.0;
  *dw = inner ? -3.0 * q + 2.25 * q * q : outer ? -0.75 * s * s : 0.0;
  *d2w = inner ? -3.0 + 4.5 * q : outer ? 1.5 * s : 0.0;
}

SPH_INLINE double sph_positive(double y) { return y > 0.0 ? y : 0.0; }

/* M5: a = (5/2 - q)_+, b = (3/2 - q)_+, c = (1/2 - q)_+;
 * w = a^4 - 5 b^4 + 10 c^4. */
SPH_INLINE void sph_quartic_w(double q, double *w, double *dw,
                                 double *d2w) {
  const double a = sph_positive(2.5 - q), b = sph_positive(1.5 - q),
               c = sph_positive(0.5 - q);
  const double a2 = a * a, b2 = b * b, c2 = c * c;
  *w = a2 * a2 - 5.0 * b2 * b2 + 10.0 * c2 * c2;
  *dw = -4.0 * (a2 * a - 5.0 * b2 * b + 10.0 * c2 * c);
  *d2w = 12.0 * (a2 - 5.0 * b2 + 10.0 * c2);
}

/* M6: a = (3 - q)_+, b = (2 - q)_+, c = (1 - q)_+;
 * w = a^5 - 6 b^5 + 15 c^5. */
SPH_INLINE void sph_quintic_w(double q, double *w, double *dw,
                                 double *d2w) {
  const double a = sph_positive(3.0 - q), b = sph_positive(2.0 - q),
               c = sph_positive(1.0 - q);
  const double a2 = a * a, b2 = b * b, c2 = c * c;
  const double a4 = a2 * a2, b4 = b2 * b2, c4 = c2 * c2;
  *w = a4 * a - 6.0 * b4 * b + 15.0 * c4 * c;
  *dw = -5.0 * (a4 - 6.0 * b4 + 15.0 * c4);
  *d2w = 20.0 * (a2 * a - 6.0 * b2 * b + 15.0 * c2 * c);
}

/* Wendland C2, C4, C6 in 1D (Dehnen & Aly 2012, table 1), r = q / 2,
 * t = (1 - r)_+. */
SPH_INLINE void sph_wendland_c2_w(double q, double *w, double *dw,
                                     double *d2w) {
  const double r = 0.5 * q, t = sph_positive(1.0 - r);
  *w = t * t * t * (1.0 + 3.0 * r);
  *dw = -6.0 * r * t * t;
  *d2w = -3.0 * t * (1.0 - 3.0 * r);
}

SPH_INLINE void sph_wendland_c4_w(double q, double *w, double *dw,
                                     double *d2w) {
  const double r = 0.5 * q, t = sph_positive(1.0 - r);
  const double t3 = t * t * t;
  *w = t3 * t * t * (1.0 + r * (5.0 + 8.0 * r));
  *dw = -7.0 * r * (1.0 + 4.0 * r) * t3 * t;
  *d2w = -3.5 * t3 * (1.0 + r * (3.0 - 24.0 * r));
}

SPH_INLINE void sph_wendland_c6_w(double q, double *w, double *dw,
                                     double *d2w) {
  const double r = 0.5 * q, t = sph_positive(1.0 - r);
  const double t2 = t * t, t5 = t2 * t2 * t;
  *w = t5 * t2 * (1.0 + r * (7.0 + r * (19.0 + 21.0 * r)));
  *dw = -3.0 * r * t5 * t * (3.0 + r * (18.0 + 35.0 * r));
  *d2w = -1.5 * t5 * (3.0 + r * (15.0 - r * (39.0 + 315.0 * r)));
}

/* Every kernel id, for the dispatch below. */
#define SPH_KERNEL_IDS(X)                                                \
  X(SPH_KERNEL_CUBIC_SPLINE) X(SPH_KERNEL_QUARTIC) X(SPH_KERNEL_QUINTIC) \
  X(SPH_KERNEL_WENDLAND_C2) X(SPH_KERNEL_WENDLAND_C4)                   \
  X(SPH_KERNEL_WENDLAND_C6)

/* SPH_KERNEL_SPECIALISE(K) runs SPH_KERNEL_BODY_ (a statement the caller
 * defines) with `k` a copy of *K whose id is the constant of each case, so
 * that the kernel switches in the inlined loops of the body fold away and
 * the loops are compiled once per kernel (a switch per pair cost 10% of the
 * force evaluation, measured with callgrind).  A kernel id missing from
 * SPH_KERNEL_IDS is a compile error (-Wswitch). */
#define SPH_KERNEL_CASE_(ID) \
  case ID:                   \
    k.id = ID;               \
    SPH_KERNEL_BODY_;        \
    break;
#define SPH_KERNEL_SPECIALISE(K)       \
  do {                                 \
    sph_kernel_type k = *(K);          \
    switch ((K)->id) {                 \
      SPH_KERNEL_IDS(SPH_KERNEL_CASE_) \
    }                                  \
  } while (0)

/* w(q), dw/dq and d2w/dq2 of kernel K. */
SPH_INLINE void sph_kernel_w(const sph_kernel_type *K, double q, double *w,
                                double *dw, double *d2w) {
  switch (K->id) {
    case SPH_KERNEL_CUBIC_SPLINE: sph_cubic_spline_w(q, w, dw, d2w); return;
    case SPH_KERNEL_QUARTIC: sph_quartic_w(q, w, dw, d2w); return;
    case SPH_KERNEL_QUINTIC: sph_quintic_w(q, w, dw, d2w); return;
    case SPH_KERNEL_WENDLAND_C2: sph_wendland_c2_w(q, w, dw, d2w); return;
    case SPH_KERNEL_WENDLAND_C4: sph_wendland_c4_w(q, w, dw, d2w); return;
    case SPH_KERNEL_WENDLAND_C6: sph_wendland_c6_w(q, w, dw, d2w); return;
  }
  *w = *dw = *d2w = 0.0; /* not reached: every id has its case */
}

/* dw/dq of kernel K (the compiler drops the unused w and w''). */
SPH_INLINE double sph_kernel_dw(const sph_kernel_type *K, double q) {
  double w, dw, d2w;
  sph_kernel_w(K, q, &w, &dw, &d2w);
  return dw;
}

#endif
