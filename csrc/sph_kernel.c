/* sph_kernel.c: the kernels of docs/physics.md section 3.2 as descriptors,
 * and the lattice sum behind the lattice-consistent masses (section 18.1).
 *   cubic_spline (M4; Monaghan 1992, ARA&A 30, 543)  R = 2,   sigma = 2/3
 *   quartic (M5; Schoenberg 1946)                     R = 5/2, sigma = 1/24
 *   quintic (M6; Schoenberg 1946)                     R = 3,   sigma = 1/120
 *   wendland_c2, _c4, _c6 (Wendland 1995; Dehnen & Aly 2012, MNRAS 425,
 *     1068, table 1, 1D)                              R = 2,   sigma = 5/8,
 *                                                     3/4, 55/64
 * evaluated by the inline functions of sph_kernel.h.  The lattice ratio is
 * found with GSL's Brent solver.
 */
#include "sph_kernel.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include <gsl/gsl_roots.h>

#define EVAL(kernel)                                                \
  static void kernel##_eval(double q, double *w, double *dw) {     \
    double d2w;                                                     \
    sph_##kernel##_w(q, w, dw, &d2w);                               \
  }
EVAL(cubic_spline)
EVAL(quartic)
EVAL(quintic)
EVAL(wendland_c2)
EVAL(wendland_c4)
EVAL(wendland_c6)
#undef EVAL

const sph_kernel_type sph_kernel_cubic_spline = {
    .name = "cubic_spline",
    .doc = "M4 cubic B-spline, support 2h (Monaghan 1992)",
    .id = SPH_KERNEL_CUBIC_SPLINE,
    .support = 2.0,
    .sigma = 2.0 / 3.0,
    .eval = cubic_spline_eval,
};

const sph_kernel_type sph_kernel_quartic = {
    .name = "quartic",
    .doc = "M5 quartic B-spline, support 2.5h",
    .id = SPH_KERNEL_QUARTIC,
    .support = 2.5,
    .sigma = 1.0 / 24.0,
    .eval = quartic_eval,
};

const sph_kernel_type sph_kernel_quintic = {
    .name = "quintic",
    .doc = "M6 quintic B-spline, support 3h",
    .id = SPH_KERNEL_QUINTIC,
    .support = 3.0,
    .sigma = 1.0 / 120.0,
    .eval = quintic_eval,
};

const sph_kernel_type sph_kernel_wendland_c2 = {
    .name = "wendland_c2",
    .doc = "Wendland C2 in 1D, support 2h (Dehnen & Aly 2012)",
    .id = SPH_KERNEL_WENDLAND_C2,
    .support = 2.0,
    .sigma = 5.0 / 8.0,
    .eval = wendland_c2_eval,
};

const sph_kernel_type sph_kernel_wendland_c4 = {
    .name = "wendland_c4",
    .doc = "Wendland C4 in 1D, support 2h (Dehnen & Aly 2012)",
    .id = SPH_KERNEL_WENDLAND_C4,
    .support = 2.0,
    .sigma = 3.0 / 4.0,
    .eval = wendland_c4_eval,
};

const sph_kernel_type sph_kernel_wendland_c6 = {
    .name = "wendland_c6",
    .doc = "Wendland C6 in 1D, support 2h (Dehnen & Aly 2012)",
    .id = SPH_KERNEL_WENDLAND_C6,
    .support = 2.0,
    .sigma = 55.0 / 64.0,
    .eval = wendland_c6_eval,
};

const sph_kernel_type *const sph_kernels[] = {
    &sph_kernel_cubic_spline, &sph_kernel_quartic,     &sph_kernel_quintic,
    &sph_kernel_wendland_c2,  &sph_kernel_wendland_c4, &sph_kernel_wendland_c6,
    NULL};

const sph_kernel_type *sph_kernel_lookup(const char *name) {
  for (size_t i = 0; sph_kernels[i] != NULL; i++)
    if (strcmp(sph_kernels[i]->name, name) == 0) return sph_kernels[i];
  return NULL;
}

int sph_kernel_eval(const char *name, double q, double *w, double *dw,
                    double *d2w) {
  const sph_kernel_type *K = sph_kernel_lookup(name);
  if (K == NULL) return GSL_EINVAL;
  sph_kernel_w(K, q, w, dw, d2w);
  return GSL_SUCCESS;
}

/* GCC's resolver of the clones tests the same two bits of libgcc's CPU
 * model as __builtin_cpu_supports("x86-64-v4") and ("x86-64-v3"), in that
 * order (read in its code with objdump, GCC 12), so this is its choice. */
const char *sph_walks_version(void) {
#if defined(SPH_VECTOR_DISPATCH)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4";
  if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3";
  return "x86-64";
#elif defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && \
    defined(__AVX512VL__)
  return "x86-64-v4 (one version)";
#elif defined(__AVX2__) && defined(__FMA__)
  return "x86-64-v3 (one version)";
#elif defined(__x86_64__)
  return "x86-64 (one version)";
#else
  return "one version";
#endif
}

double sph_kernel_lattice_sum(const sph_kernel_type *K, double s) {
  double w, dw, d2w, sum;
  sph_kernel_w(K, 0.0, &w, &dw, &d2w);
  sum = w;
  /* Outwards from k = 1 (the terms fall), each side once. */
  for (double k = 1.0; k < K->support * s; k += 1.0) {
    sph_kernel_w(K, k / s, &w, &dw, &d2w);
    sum += 2.0 * w;
  }
  return K->sigma / s * sum;
}

typedef struct {
  const sph_kernel_type *K;
  double eta;
} lattice_problem;

/* s (1 + b(s)) - eta: increasing in s. */
static double excess(double s, void *params) {
  const lattice_problem *p = params;
  return s * sph_kernel_lattice_sum(p->K, s) - p->eta;
}

int sph_kernel_lattice_ratio(const sph_kernel_type *K, double eta, double *s,
                             sph_error_record *err) {
  double w0, dw, d2w;
  sph_kernel_w(K, 0.0, &w0, &dw, &d2w);
  /* s (1 + b) runs from sigma w(0) (s -> 0: the self term alone) and
   * grows about as s; the root lies in (0, eta + R]. */
  if (!(eta > K->sigma * w0))
    return sph_error(err, GSL_EINVAL,
                     "invalid eta = %.17g: must exceed %.17g (sigma w(0) of "
                     "the %s kernel)", eta, K->sigma * w0, K->name);
  lattice_problem params = {K, eta};
  gsl_function f = {excess, &params};
  double lo = 1e-3, hi = eta + K->support;
  while (excess(lo, &params) >= 0.0) lo *= 0.5;
  gsl_root_fsolver *solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (solver == NULL)
    return sph_error(err, GSL_ENOMEM, "cannot allocate the root solver");
  gsl_root_fsolver_set(solver, &f, lo, hi);
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
    status = gsl_root_fsolver_iterate(solver);
    if (status) break;
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(solver),
                                    gsl_root_fsolver_x_upper(solver), 0.0,
                                    1e-15);
  }
  *s = gsl_root_fsolver_root(solver);
  gsl_root_fsolver_free(solver);
  if (status)
    return sph_error(err, GSL_EMAXITER,
                     "lattice ratio of the %s kernel at eta = %.17g did not "
                     "converge", K->name, eta);
  return GSL_SUCCESS;
}

double sph_lattice_sum(const char *name, double s) {
  const sph_kernel_type *K = sph_kernel_lookup(name);
  return K == NULL ? NAN : sph_kernel_lattice_sum(K, s);
}

int sph_lattice_ratio(const char *name, double eta, double *s) {
  sph_error_record err;
  const sph_kernel_type *K = sph_kernel_lookup(name);
  return K == NULL ? GSL_EINVAL : sph_kernel_lattice_ratio(K, eta, s, &err);
}
