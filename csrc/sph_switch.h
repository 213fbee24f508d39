/* sph_switch.h: the viscosity switches (docs/physics.md 7.2-7.4): the rate
 * of change of each particle's alpha under mm97 (Morris & Monaghan 1997,
 * JCP 136, 41, eq. 16, with the source of Rosswog et al. 2000, A&A 360,
 * 171, eq. 12) and cd10 (Cullen & Dehnen 2010, MNRAS 408, 669, eqs. 13-16
 * in 1D), the clamp into [alpha_min, alpha_max] and cd10's raise, and
 * their names (which the registry lists, sph_registry.h). */
#ifndef SPH_SWITCH_H
#define SPH_SWITCH_H

#include "sph_particles.h"

/* The viscosity switches' names (docs/physics.md 7.2-7.4), in the order of
 * sph_viscosity_id; NULL-terminated. */
extern const char *const sph_viscosities[];

/* In the order of sph_viscosities. */
typedef enum {
  SPH_VISCOSITY_FIXED,
  SPH_VISCOSITY_MM97,
  SPH_VISCOSITY_CD10
} sph_viscosity_id;

/* The id of a name of sph_viscosities, or -1 for another name. */
int sph_viscosity_lookup(const char *name);

/* d alpha/dt of every particle into p->dalphadt, which holds (div v) from
 * sph_forces; cd10 also needs sph_forces_cd10's sums in p->target and
 * p->vsig, and leaves its target_a in p->target.  `support` is the
 * kernel's R. */
void sph_switch_rates(sph_particles *p, sph_viscosity_id id, double support);

/* alpha clamped into [alpha_min, alpha_max] (7.2); a NaN stays a NaN, for
 * the state's check to find. */
static inline double sph_switch_clamp(const sph_particles *p, double alpha) {
  if (alpha < p->alpha_min) return p->alpha_min;
  return alpha > p->alpha_max ? p->alpha_max : alpha;
}

/* to = from + dt d alpha/dt, clamped (every update of alpha, 11.4); `to`
 * may be `from`. */
void sph_switch_advance(sph_particles *p, const double *from, double dt,
                        double *to);

/* cd10's raise at the end of a step (7.4): alpha_a = target_a where the
 * target exceeds it. */
void sph_switch_raise(sph_particles *p);

#endif
