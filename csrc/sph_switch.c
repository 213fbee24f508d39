/* sph_switch.c: the viscosity switches (see the header).
 *
 *   mm97: d alpha/dt = -(alpha - alpha_min) / tau + max(-(div v), 0) (alpha_max - alpha),
 *         1/tau = l c / h, l = 0.1;
 *   cd10: A = max(-(d div v/dt), 0),  d div v/dt = (div a) - (div v)^2,
 *         vsig = max(c, max_b vsig_ab),  H = R h,
 *         alpha_loc = alpha_max H^2 A / (vsig^2 + H^2 A)   (0 when A = 0),
 *         target = max(alpha_loc, alpha_min),  1/tau = 2 l vsig / H, l = 0.05,
 *         d alpha/dt = (target - alpha) / tau where alpha > target, else 0.
 * A cold gas (c = 0, or vsig = 0) has 1/tau = 0: no decay.
 */
#include "sph_switch.h"

#include <string.h>

const char *const sph_viscosities[] = {"fixed", "mm97", "cd10", NULL};

int sph_viscosity_lookup(const char *name) {
  for (int i = 0; sph_viscosities[i] != NULL; i++)
    if (strcmp(sph_viscosities[i], name) == 0) return i;
  return -1;
}

static void mm97_rates(sph_particles *p) {
  const double *h = p->h->data, *c = p->c->data, *alpha = p->alpha;
  const double lo = p->alpha_min, hi = p->alpha_max;
  double *rate = p->dalphadt; /* holds (div v) */
  for (size_t a = 0; a < p->n; a++) {
    const double compression = -rate[a] > 0.0 ? -rate[a] : 0.0;
    rate[a] = -(alpha[a] - lo) * (0.1 * c[a] / h[a]) +
              compression * (hi - alpha[a]);
  }
}

static void cd10_rates(sph_particles *p, double support) {
  const double *h = p->h->data, *c = p->c->data, *omega = p->omega->data,
               *rho = p->rho->data, *alpha = p->alpha, *vsig = p->vsig;
  const double lo = p->alpha_min, hi = p->alpha_max;
  double *rate = p->dalphadt, *target = p->target;
  for (size_t a = 0; a < p->n; a++) {
    const double div_v = rate[a];
    const double div_a = -target[a] / (omega[a] * rho[a]);
    const double shock = -(div_a - div_v * div_v); /* A before its max */
    const double A = shock > 0.0 ? shock : 0.0;
    const double vs = vsig[a] > c[a] ? vsig[a] : c[a];
    const double H = support * h[a], H2A = H * H * A;
    const double local = A > 0.0 ? hi * H2A / (vs * vs + H2A) : 0.0;
    target[a] = local > lo ? local : lo;
    rate[a] = alpha[a] > target[a]
                  ? (target[a] - alpha[a]) * (2.0 * 0.05 * vs / H)
                  : 0.0;
  }
}

void sph_switch_rates(sph_particles *p, sph_viscosity_id id, double support) {
  switch (id) {
    case SPH_VISCOSITY_FIXED: return;
    case SPH_VISCOSITY_MM97: mm97_rates(p); return;
    case SPH_VISCOSITY_CD10: cd10_rates(p, support); return;
  }
}

void sph_switch_advance(sph_particles *p, const double *from, double dt,
                        double *to) {
  const double *rate = p->dalphadt;
  for (size_t a = 0; a < p->n; a++)
    to[a] = sph_switch_clamp(p, from[a] + dt * rate[a]);
}

void sph_switch_raise(sph_particles *p) {
  double *alpha = p->alpha;
  const double *target = p->target;
  for (size_t a = 0; a < p->n; a++)
    if (target[a] > alpha[a]) alpha[a] = sph_switch_clamp(p, target[a]);
}
