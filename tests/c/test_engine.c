/* tests/c/test_engine.c: C-level checks of the engine (make check): the
 * kernel's normalisation, the density of a uniform lattice, the antisymmetry
 * of the pair forces, every error path and the thread tuner's choices.  Uses GSL's gsl_test. */
#include "sph.h"
#include "sph_kernel.h"
#include "sph_tuner.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_test.h>

/* The record of failures before a simulation exists. */
static sph_error_record err;

/* `status` must be `code`, and the record `e` must hold that failure with a
 * message.  EXPECT_ERROR clears the record first, so a message left by an
 * earlier failure cannot pass for this one. */
static void expect_error(int status, int code, const char *what,
                         const sph_error_record *e) {
  gsl_test(status != code, "error path: %s (got %d, want %d: %s)", what, status,
           code, e->message);
  gsl_test(e->code != code, "error path: %s is recorded (code %d)", what,
           e->code);
  gsl_test(strlen(e->message) == 0, "error path: %s has a message", what);
}
#define EXPECT_ERROR(call, code, what)       \
  do {                                       \
    sph_error_clear(&err);                   \
    expect_error((call), (code), (what), &err); \
  } while (0)


static sph_params defaults(const char *scene, size_t n) {
  sph_params par;
  sph_params_init(&par);
  strcpy(par.scene, scene);
  par.n = n;
  sph_params_resolve(&par); /* the scene's width, EOS and gamma, explicit */
  return par;
}

/* The integral of sigma q^power w(|q|) over -R < q < R by 8-point
 * Gauss-Legendre on each piece between multiples of 1/2 (every kernel's
 * breakpoints): exact for the pieces, polynomials of degree <= 10. */
static double moment(const sph_kernel_type *K, int power) {
  gsl_integration_glfixed_table *table = gsl_integration_glfixed_table_alloc(8);
  double sum = 0.0;
  for (double lo = 0.0; lo < K->support; lo += 0.5) {
    const double hi = fmin(lo + 0.5, K->support);
    for (size_t i = 0; i < 8; i++) {
      double x, weight, w, dw;
      gsl_integration_glfixed_point(lo, hi, i, &x, &weight, table);
      K->eval(x, &w, &dw);
      sum += weight * pow(x, power) * w;
    }
  }
  gsl_integration_glfixed_table_free(table);
  return 2.0 * K->sigma * sum;
}

/* The second moment sigma int q^2 w(|q|) dq of each kernel, exact: n/12
 * for the B-spline M_n (its variance), and for the Wendland kernels the
 * rationals that integrating their polynomials exactly gives (sympy). */
static double second_moment(const char *name) {
  if (strcmp(name, "cubic_spline") == 0) return 4.0 / 12.0;
  if (strcmp(name, "quartic") == 0) return 5.0 / 12.0;
  if (strcmp(name, "quintic") == 0) return 6.0 / 12.0;
  if (strcmp(name, "wendland_c2") == 0) return 8.0 / 21.0;
  if (strcmp(name, "wendland_c4") == 0) return 4.0 / 15.0;
  return 8.0 / 39.0; /* wendland_c6 */
}

static void test_kernel(void) {
  for (size_t k = 0; sph_kernels[k] != NULL; k++) {
    const sph_kernel_type *K = sph_kernels[k];
    /* Gauss-Legendre is exact here: round-off only (1e-14 of 1). */
    gsl_test_rel(moment(K, 0), 1.0, 1e-14, "%s: integral of W", K->name);
    gsl_test_rel(moment(K, 2), second_moment(K->name), 1e-14,
                 "%s: second moment", K->name);
    double w, dw, d2w;
    for (double q = K->support; q < K->support + 1.0; q += 0.25) {
      sph_kernel_eval(K->name, q, &w, &dw, &d2w);
      gsl_test(w != 0.0 || dw != 0.0 || d2w != 0.0,
               "%s: W = W' = W'' = 0 at q = %g >= support", K->name, q);
    }
    /* w' and w'' against central differences of w and w' at q between the
     * breakpoints; step 1e-5 gives truncation ~1e-10 and round-off ~1e-11
     * relative to O(1) derivatives. */
    for (double q = 0.3; q < K->support; q += 0.4) {
      double wp, wm, dwp, dwm, d;
      sph_kernel_eval(K->name, q + 1e-5, &wp, &dwp, &d);
      sph_kernel_eval(K->name, q - 1e-5, &wm, &dwm, &d);
      sph_kernel_eval(K->name, q, &w, &dw, &d2w);
      gsl_test_abs(dw, (wp - wm) / 2e-5, 1e-8 * (1.0 + fabs(dw)),
                   "%s: w' at q = %g", K->name, q);
      gsl_test_abs(d2w, (dwp - dwm) / 2e-5, 1e-8 * (1.0 + fabs(d2w)),
                   "%s: w'' at q = %g", K->name, q);
    }
    /* The lattice ratio solves s (1 + b(s)) = eta (to the solver's 1e-15
     * relative interval, times the slope ~1). */
    double s;
    gsl_test(sph_kernel_lattice_ratio(K, 1.2, &s, &err), "%s: lattice ratio",
             K->name);
    gsl_test_rel(s * sph_kernel_lattice_sum(K, s), 1.2, 1e-14,
                 "%s: s (1 + b) = eta", K->name);
    K->eval(0.0, &w, &dw);
    EXPECT_ERROR(sph_kernel_lattice_ratio(K, K->sigma * w, &s, &err),
                 GSL_EINVAL, "lattice ratio at eta = sigma w(0)");
  }
  gsl_test(sph_kernel_lookup("cubic_spline") != &sph_kernel_cubic_spline,
           "kernel lookup by name");
  gsl_test(sph_kernel_lookup("septic") != NULL, "unknown kernel is NULL");
}

/* Every registry lists its names, NULL past the end. */
static void test_registries(void) {
  gsl_test(strcmp(sph_registry_name(SPH_REGISTRY_KERNELS, 5), "wendland_c6") != 0,
           "registry: the sixth kernel");
  gsl_test(sph_registry_name(SPH_REGISTRY_KERNELS, 6) != NULL,
           "registry: six kernels");
  gsl_test(strcmp(sph_registry_name(SPH_REGISTRY_MASS_RULES, 0), "lattice") != 0,
           "registry: mass rules");
}

/* With the mass rule "lattice", every uniform lattice starts at rho = 1 to
 * round-off for every kernel and eta (docs/physics.md section 18.1). */
static void test_lattice_masses(void) {
  static const double etas[] = {1.0, 1.2, 1.5, 2.0};
  for (size_t k = 0; sph_kernels[k] != NULL; k++)
    for (size_t e = 0; e < 4; e++) {
      sph_params par = defaults("uniform", 200);
      strcpy(par.kernel, sph_kernels[k]->name);
      par.eta = etas[e];
      sph_sim *sim;
      gsl_test(sph_sim_alloc(&sim, &par, &err), "lattice masses: alloc");
      const double *rho = sph_sim_field(sim, SPH_FIELD_RHO);
      /* The h solve's tolerance 1e-12 in h moves rho by up to ~1e-12. */
      for (size_t a = 0; a < par.n; a += 199)
        gsl_test_rel(rho[a], 1.0, 2e-12, "%s, eta %g: rho[%zu] = 1",
                     par.kernel, par.eta, a);
      sph_sim_free(sim);
    }
}

/* The original's masses m = rho0 dx: the kernel sum's bias shows. */
static void test_uniform_density(void) {
  sph_params par = defaults("uniform", 100);
  strcpy(par.mass, "spacing");
  sph_sim *sim;
  gsl_test(sph_sim_alloc(&sim, &par, &err), "uniform lattice: alloc");
  const double *rho = sph_sim_field(sim, SPH_FIELD_RHO);
  const double *h = sph_sim_field(sim, SPH_FIELD_H);
  const double dx = par.width / (double)par.n;
  /* 1.0034015 and 1.2955931 solve rho(h) = eta m / h on an infinite
   * lattice for eta = 1.3 (the numpy twin gets the same); the walls' ghosts
   * make the end particles see that lattice too, to round-off (1e-12). */
  for (size_t a = 0; a < par.n; a += par.n - 1) {
    gsl_test_rel(rho[a], 1.0034014830999, 1e-12, "uniform: rho[%zu]", a);
    gsl_test_rel(h[a] / dx, 1.2955930620948, 1e-12, "uniform: h[%zu]/dx", a);
  }
  sph_sim_free(sim);

  /* Fixed h = 1.3 dx: rho = sum_b m W(b dx, h) = 1.00340149 (summed by
   * hand over the 5 neighbours within 2h on each side). */
  par.smoothing_length = 1.3 * dx;
  gsl_test(sph_sim_alloc(&sim, &par, &err), "uniform lattice, fixed h: alloc");
  rho = sph_sim_field(sim, SPH_FIELD_RHO);
  double expected = 0.0, w, dw;
  for (int b = -3; b <= 3; b++) {
    sph_kernel_cubic_spline.eval(fabs((double)b) / 1.3, &w, &dw);
    expected += (2.0 / 3.0) / 1.3 * w;
  }
  gsl_test_rel(rho[0], expected, 1e-14, "uniform, fixed h: rho at the wall");
  gsl_test_rel(rho[50], expected, 1e-14, "uniform, fixed h: rho inside");
  sph_sim_free(sim);
}

/* Particles far from both walls (no ghosts): every pair force is exactly
 * antisymmetric, so sum m dv/dt vanishes to round-off and, with the
 * conservative energy equation, so does d/dt of the total energy. */
static void test_antisymmetry(void) {
  enum { N = 64 };
  double x[N], v[N], u[N], m[N];
  srand(1);
  for (int a = 0; a < N; a++) {
    x[a] = -0.2 + 0.4 * (a + 0.5 + 0.3 * (rand() / (double)RAND_MAX - 0.5)) / N;
    v[a] = rand() / (double)RAND_MAX - 0.5;
    u[a] = 1.0 + rand() / (double)RAND_MAX;
    m[a] = (1.0 + 0.5 * rand() / (double)RAND_MAX) / N;
  }
  sph_params par = defaults("uniform", N);
  strcpy(par.eos, "ideal");
  sph_sim *sim;
  gsl_test(sph_sim_alloc_arrays(&sim, &par, x, v, u, m, &err), "antisymmetry: alloc");
  gsl_test(sph_sim_ghosts(sim) != 0, "antisymmetry: no ghosts");
  const double *dv = sph_sim_field(sim, SPH_FIELD_DVDT),
               *du = sph_sim_field(sim, SPH_FIELD_DUDT);
  double force = 0.0, scale = 0.0, power = 0.0, power_scale = 0.0;
  for (int a = 0; a < N; a++) {
    force += m[a] * dv[a];
    scale += fabs(m[a] * dv[a]);
    power += m[a] * (v[a] * dv[a] + du[a]);
    power_scale += fabs(m[a] * v[a] * dv[a]) + fabs(m[a] * du[a]);
  }
  /* N terms of size ~scale/N each carry round-off ~1e-16: 1e-14 allows
   * two orders of magnitude of accumulation. */
  gsl_test(fabs(force) > 1e-14 * scale, "antisymmetry: sum m dv/dt = %g",
           force);
  gsl_test(fabs(power) > 1e-14 * power_scale,
           "antisymmetry: d/dt total energy = %g", power);
  sph_sim_free(sim);
}

static void test_errors(void) {
  sph_sim *sim = (sph_sim *)1;
  sph_params par = defaults("nonsense", 10);
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "unknown scene");
  gsl_test(sim != NULL, "failed alloc leaves NULL");
  par = defaults("uniform", 0);
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "N = 0");
  par = defaults("uniform", 10);
  par.width = NAN;
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "width = nan");
  par = defaults("uniform", 10);
  strcpy(par.eos, "vdw");
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "unknown EOS");
  par = defaults("uniform", 10);
  par.smoothing_length = 0.6;
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "h > width/2");

  /* Two particles need h = 1.3 L/2 > L/2: no root in (0, L/2]. */
  par = defaults("uniform", 2);
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EMAXITER, "h solve: no root");
  gsl_test(strcmp(err.quantity, "h") != 0, "h failure names h");
  par = defaults("shock_tube", 90);
  par.h_maxiter = 1;
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EMAXITER, "h solve: maxiter");

  double x[3] = {-0.1, 0.2, 0.1}, v[3] = {0}, u[3] = {1, 1, 1},
         m[3] = {1, 1, 1};
  par = defaults("uniform", 3);
  EXPECT_ERROR(sph_sim_alloc_arrays(&sim, &par, x, v, u, m, &err), GSL_EINVAL, "unsorted x");
  x[2] = 0.3;
  u[1] = -1;
  EXPECT_ERROR(sph_sim_alloc_arrays(&sim, &par, x, v, u, m, &err), GSL_EINVAL, "negative u");
  u[1] = 1;
  x[2] = 0.5; /* on the right wall: its own mirror image */
  EXPECT_ERROR(sph_sim_alloc_arrays(&sim, &par, x, v, u, m, &err), GSL_EINVAL,
               "particle on a wall");
  x[2] = 0.2; /* two particles at one place */
  EXPECT_ERROR(sph_sim_alloc_arrays(&sim, &par, x, v, u, m, &err), GSL_EINVAL,
               "duplicate position");
  x[2] = 0.3;
  par.eta = 0.6; /* below sigma w(0) = 2/3: the h solve has no root */
  EXPECT_ERROR(sph_sim_alloc_arrays(&sim, &par, x, v, u, m, &err), GSL_EINVAL,
               "eta too small for the kernel");
  gsl_test(strstr(err.message, "eta") == NULL, "eta message names eta");
  par = defaults("uniform", 1000000000);
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_ENOMEM,
               "N = 1e9: more than the machine's memory");
  /* At least 18 arrays of 8 bytes and 2 image depths per 64 particles. */
  gsl_test(sph_sim_memory(&par) < 144.25e9, "memory estimate: 144.25 B/particle");

  /* A blow-up: a huge fixed step on the shock tube. */
  par = defaults("shock_tube", 90);
  strcpy(par.eos, "ideal");
  gsl_test(sph_sim_alloc(&sim, &par, &err), "blow-up: alloc");
  double rho5 = sph_sim_field(sim, SPH_FIELD_RHO)[5], dt;
  int status = sph_sim_step(sim, 1.0, INFINITY, &dt);
  const sph_error_record *record = sph_sim_error(sim);
  gsl_test(status != GSL_ERUNAWAY && status != GSL_EMAXITER,
           "blow-up: dt = 1 fails (%s)", record->message);
  gsl_test(record->code != status, "blow-up: recorded in the simulation");
  gsl_test(sph_sim_t(sim) != 0.0 || sph_sim_steps(sim) != 0,
           "blow-up: t and steps unchanged");
  gsl_test_rel(sph_sim_field(sim, SPH_FIELD_RHO)[5], rho5, 1e-14,
               "blow-up: state rolled back");
  gsl_test(isnan(record->t), "blow-up: failure time recorded");
  gsl_test(sph_sim_step(sim, 1e-4, INFINITY, &dt), "a good step after it");
  gsl_test(record->code != GSL_SUCCESS, "a good step clears the record");
  sph_sim_free(sim);

  par = defaults("shock_tube", 90);
  par.dt_min = 1.0;
  gsl_test(sph_sim_alloc(&sim, &par, &err), "dt_min: alloc");
  expect_error(sph_sim_step(sim, 0.0, INFINITY, &dt), GSL_ETOL,
               "timestep collapse", sph_sim_error(sim));
  sph_sim_free(sim);
  par = defaults("shock_tube", 90);
  par.max_steps = 2;
  gsl_test(sph_sim_alloc(&sim, &par, &err), "max_steps: alloc");
  gsl_test(sph_sim_advance(sim, 0.1) != GSL_ETOL, "step limit");
  gsl_test(sph_sim_steps(sim) != 2, "step limit: 2 steps taken");
  expect_error(sph_run(sim, 1.0, 0.1, "/nonexistent/dir/out.tsv", NULL, NULL,
                       NULL), GSL_EFAILED, "output in a missing dir",
               sph_sim_error(sim));
  expect_error(sph_run(sim, 1e300, 1e-10, "unused.tsv", NULL, NULL, NULL),
               GSL_EINVAL, "1e310 dumps", sph_sim_error(sim));
  sph_sim_free(sim);
}

/* Two simulations keep their own records: a failure of one leaves the
 * other's untouched. */
static void test_records_apart(void) {
  sph_params par = defaults("shock_tube", 90);
  sph_sim *a, *b;
  gsl_test(sph_sim_alloc(&a, &par, &err) || sph_sim_alloc(&b, &par, &err),
           "records: alloc");
  double dt;
  gsl_test(sph_sim_step(a, 10.0, INFINITY, &dt) == GSL_SUCCESS,
           "records: a fails");
  gsl_test(sph_sim_step(b, 1e-5, INFINITY, &dt), "records: b steps");
  gsl_test(sph_sim_error(a)->code == GSL_SUCCESS, "records: a keeps its own");
  gsl_test(sph_sim_error(b)->code != GSL_SUCCESS ||
               sph_sim_error(b)->message[0] != '\0',
           "records: b's is clear");
  sph_sim_free(a);
  sph_sim_free(b);
}

/* The dump schedule (docs/physics.md section 16), counts checked before
 * any conversion to an integer. */
static void test_dumps(void) {
  gsl_test(sph_dump_count(0.2, 0.01) != 20, "dumps: 0.2 / 0.01");
  gsl_test(sph_dump_count(0.0, 0.01) != 0, "dumps: none for a zero span");
  gsl_test(sph_dump_count(0.005, 0.01) != 1, "dumps: one for a short span");
  gsl_test(sph_dump_count(1e300, 1e-10) != -1, "dumps: 1e310 refused");
  gsl_test(sph_dump_count(1.0, 1e-8) != SPH_DUMPS_MAX, "dumps: 1e8 allowed");
  gsl_test(sph_dump_count(1.0, 0.99e-8) != -1, "dumps: 1.01e8 refused");
  gsl_test(sph_dump_time(20, 0.2, 0.01) != 0.2, "dumps: the last at the end");
}

/* The energy log's path: the extension replaced, a leading dot is no
 * extension, a .ev path gets .ev appended. */
static void test_energy_path(void) {
  static const char *cases[][2] = {
      {"shock.tsv", "shock.ev"},   {"out/run", "out/run.ev"},
      {".hidden", ".hidden.ev"},   {"d/.h", "d/.h.ev"},
      {"a.ev", "a.ev.ev"},         {"d.x/f", "d.x/f.ev"},
      {"..a.b", "..a.ev"},         {"a.", "a.ev"}};
  char buf[64];
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    gsl_test(sph_output_energy_path(cases[i][0], buf, sizeof buf, &err),
             "energy path of %s", cases[i][0]);
    gsl_test(strcmp(buf, cases[i][1]) != 0, "energy path of %s: %s", cases[i][0],
             buf);
  }
  EXPECT_ERROR(sph_output_energy_path("abc.tsv", buf, 6, &err), GSL_EINVAL,
               "energy path too long");
}

/* Turning GSL's handler off hands back the one it replaced. */
static void host_handler(const char *reason, const char *file, int line,
                         int gsl_errno) {
  (void)reason, (void)file, (void)line, (void)gsl_errno;
}

/* The viscosity switches (docs/physics.md 7.2-7.4): their names, their
 * parameters' checks, the memory they add, the alpha fields and a run. */
static void test_switches(void) {
  gsl_test(strcmp(sph_registry_name(SPH_REGISTRY_VISCOSITIES, 2), "cd10") != 0 ||
               sph_registry_name(SPH_REGISTRY_VISCOSITIES, 3) != NULL,
           "registry: fixed, mm97, cd10");
  sph_sim *sim;
  sph_params par = defaults("uniform", 20);
  strcpy(par.viscosity, "nope");
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "unknown viscosity");
  gsl_test(strstr(err.message, "viscosity") == NULL, "the message names viscosity");
  par = defaults("uniform", 20);
  par.alpha_min = -0.5;
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "alpha_min < 0");
  gsl_test(strstr(err.message, "alpha_min") == NULL, "the message names alpha_min");
  strcpy(par.viscosity, "mm97");
  par.alpha_min = 2.0; /* > alpha = 1 */
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "alpha_min > alpha");
  par.alpha_min = NAN;
  EXPECT_ERROR(sph_sim_alloc(&sim, &par, &err), GSL_EINVAL, "alpha_min = nan");

  /* fixed: 18 arrays of 8 bytes and 0.25 B of image depths (2 doubles per
   * 64 particles), nothing for alpha; a switch: 6 more arrays. */
  par = defaults("uniform", 1000000);
  const double fixed = sph_sim_memory(&par) / 1e6;
  strcpy(par.viscosity, "cd10");
  const double switched = sph_sim_memory(&par) / 1e6;
  gsl_test(!(fixed >= 144.25 && fixed < 144.35), "fixed: 144.25 bytes per particle (%g)", fixed);
  gsl_test(!(switched - fixed > 47.9 && switched - fixed < 48.1),
           "a switch: 48 more (%g)", switched - fixed);

  /* Under fixed the alpha fields read as alpha and 0; under a switch alpha
   * starts at alpha_max and stays in [alpha_min, alpha_max]. */
  par = defaults("shock_tube", 90);
  strcpy(par.eos, "ideal");
  par.alpha = 0.8;
  sph_sim_alloc(&sim, &par, &err);
  const double *alpha = sph_sim_field(sim, SPH_FIELD_ALPHA),
               *rate = sph_sim_field(sim, SPH_FIELD_DALPHADT);
  gsl_test(alpha == NULL || alpha[0] != 0.8 || alpha[89] != 0.8 || rate[45] != 0.0,
           "fixed: alpha = 0.8 and d alpha/dt = 0 everywhere");
  sph_sim_free(sim);
  for (int v = 1; v <= 2; v++) {
    strcpy(par.viscosity, sph_registry_name(SPH_REGISTRY_VISCOSITIES, (size_t)v));
    par.alpha_min = 0.2;
    gsl_test(sph_sim_alloc(&sim, &par, &err), "%s: alloc", par.viscosity);
    alpha = sph_sim_field(sim, SPH_FIELD_ALPHA);
    gsl_test(alpha[0] != 0.8, "%s: alpha starts at alpha_max", par.viscosity);
    gsl_test(sph_sim_advance(sim, 0.05), "%s: a run", par.viscosity);
    int inside = 1, moved = 0;
    for (size_t a = 0; a < 90; a++) {
      inside &= alpha[a] >= 0.2 && alpha[a] <= 0.8;
      moved |= alpha[a] < 0.8;
    }
    gsl_test(!inside || !moved, "%s: alpha in [0.2, 0.8], and moved", par.viscosity);
    sph_sim_free(sim);
  }

  /* A restart's alpha must be finite. */
  double x[3] = {-0.1, 0.0, 0.1}, v[3] = {0}, u[3] = {1, 1, 1}, m[3] = {0.1, 0.1, 0.1},
         a[3] = {0.5, NAN, 0.5};
  par = defaults("uniform", 3);
  strcpy(par.viscosity, "mm97");
  par.smoothing_length = 0.1;
  EXPECT_ERROR(sph_sim_alloc_restart(&sim, &par, x, v, u, m, NULL, a, 0.0, &err),
               GSL_EINVAL, "restart: a non-finite alpha");
  gsl_test(strstr(err.message, "alpha") == NULL, "the message names alpha");
}

/* The tuner on a made-up 2-core machine: a step takes `one` seconds on one
 * thread and `two` on more; the other core is idle unless `busy` (a busy
 * loop) or our second thread runs on it.  Returns how many of `steps`
 * steps ran on more than one thread; *last_two: the last step that did
 * (-1: none).  The bounds below count the steps the schedule puts on one
 * thread: waiting for a window of 50 ms, and one probe of one thread per
 * period of 16, 32, ... 1024 steps (6 of them in 1000 steps). */
static sph_cpu_usage machine = {0.0, 0.0, 2};
static int fake_usage(sph_cpu_usage *now) {
  *now = machine;
  return 1;
}
static int fake_unknown(sph_cpu_usage *now) {
  (void)now;
  return 0;
}

static long run_tuner(sph_tuner *t, long steps, double one, double two,
                      int busy, double *now, long *last_two) {
  long on_two = 0;
  *last_two = -1;
  for (long s = 0; s < steps; s++) {
    const int threads = sph_tuner_threads(t);
    const double seconds = threads > 1 ? two : one;
    *now += seconds;
    /* Two threads (or more) with the busy loop share two cores three ways. */
    machine.own += threads == 1 ? seconds : busy ? 4.0 / 3.0 * seconds
                                                  : 2.0 * seconds;
    if (threads == 1 && !busy) machine.idle += seconds;
    if (threads > 1) {
      on_two++;
      *last_two = s;
    }
    sph_tuner_record(t, seconds, *now);
  }
  return on_two;
}

static void test_tuner(void) {
  sph_tuner t;
  long last;
  double now = 0.0;
  /* Idle, two threads faster (0.6 of one, as at N = 1e5): probed once a
   * window of 50 ms has passed, one that starts with a first evaluation on
   * both threads (as in sph_sim.c: it is this process's CPU time, not the
   * others'), then they hold, but for one probe of one thread per period
   * (16, 32, ... steps). */

  sph_tuner_init(&t, 2, fake_usage, now);
  machine.own += 2 * 0.030;
  now += 0.030;
  long two = run_tuner(&t, 1000, 0.010, 0.006, 0, &now, &last);
  /* Three steps at most before the window (30 ms of evaluation, 10 ms
   * steps), the probes. */
  gsl_test(two < 1000 - 3 - 6, "tuner, idle: two threads on %ld of 1000 steps",
           two);
  /* The other core gets busy (two threads now take 4 times one): back to
   * one within a few steps (the average of two weighs the last 4), and no
   * probe of two while the core stays busy. */
  two = run_tuner(&t, 5000, 0.010, 0.040, 1, &now, &last);
  gsl_test(two != 1 || last != 0,
           "tuner, busy: %ld steps on two threads, the last %ld", two, last);
  /* The machine idle again: two threads come back within a period. */
  two = run_tuner(&t, 1000, 0.010, 0.006, 0, &now, &last);
  /* Two looks at the cores 16 steps apart at most (the first window may
   * still hold busy steps), then the probes. */
  gsl_test(two < 1000 - 2 * 16 - 6,
           "tuner, idle again: two threads on %ld of 1000", two);
  /* Busy from the start: never two threads. */
  sph_tuner_init(&t, 2, fake_usage, now);
  two = run_tuner(&t, 5000, 0.010, 0.040, 1, &now, &last);
  gsl_test(two != 0, "tuner, busy from the start: %ld steps on two", two);
  /* Idle but two threads slower (small N): probes only, the first and one
   * per period of 16, 32, ... 1024 steps: 10 in 5000 steps. */
  sph_tuner_init(&t, 2, fake_usage, now);
  two = run_tuner(&t, 5000, 0.010, 0.012, 0, &now, &last);
  gsl_test(two == 0 || two > 10, "tuner, two slower: %ld probes", two);
  /* No usage clock (not Linux): probes regardless, as on an idle machine. */
  sph_tuner_init(&t, 2, fake_unknown, now);
  two = run_tuner(&t, 1000, 0.010, 0.006, 1, &now, &last);
  /* Five 10 ms steps of window (as if idle), the probes. */
  gsl_test(two < 1000 - 5 - 6,
           "tuner, no usage clock: two threads on %ld of 1000", two);
  /* Four threads allowed on two cores: they need only the one other core
   * free, as two do. */
  sph_tuner_init(&t, 4, fake_usage, now);
  two = run_tuner(&t, 1000, 0.010, 0.006, 0, &now, &last);
  gsl_test(two < 1000 - 5 - 6, "tuner, 4 threads on 2 cores: on %ld of 1000",
           two);
  /* SPH_THREADS's count: every step on it, however much faster one thread
   * is and however busy the other core. */
  sph_tuner_init(&t, 2, fake_usage, now);
  sph_tuner_fix(&t, 2);
  two = run_tuner(&t, 100, 0.010, 0.040, 1, &now, &last);
  gsl_test(two != 100, "tuner, fixed at two threads: on %ld of 100", two);
  /* One thread allowed: nothing to tune. */
  sph_tuner_init(&t, 1, fake_usage, now);
  two = run_tuner(&t, 100, 0.010, 0.006, 0, &now, &last);
  gsl_test(two != 0, "tuner, one thread allowed: %ld steps on two", two);
  sph_cpu_usage usage = {-1.0, -1.0, 0};
  const int read = sph_cpu_usage_now(&usage);
#ifdef __linux__
  gsl_test(!read, "the machine's usage is read on Linux");
#endif
  gsl_test(read && !(usage.idle >= 0.0 && usage.own > 0.0 && usage.cores >= 1),
           "the machine's usage is read (idle %g s, own %g s, %d cores)",
           usage.idle, usage.own, usage.cores);
}

int main(void) {
  gsl_set_error_handler(host_handler);
  gsl_test(sph_error_gsl_handler_off() != host_handler,
           "the host's GSL handler is handed back");
  test_kernel();
  test_registries();
  test_lattice_masses();
  test_uniform_density();
  test_antisymmetry();
  test_errors();
  test_records_apart();
  test_dumps();
  test_energy_path();
  test_switches();
  test_tuner();
  return gsl_test_summary();
}
