/* sph_eos.h: equations of state as const descriptors, looked up by name. */
#ifndef SPH_EOS_H
#define SPH_EOS_H

#include "sph_particles.h"

typedef struct {
  double gamma; /* adiabatic index (ideal gas) */
  double cs;    /* sound speed (isothermal) */
} sph_eos_params;

typedef struct {
  const char *name;
  const char *doc;
  int evolves_energy; /* 1: du/dt is integrated; 0: u is held constant */
  /* P and c of particles begin ... end-1 from rho and u. */
  void (*pressure)(sph_particles *p, const sph_eos_params *par, size_t begin,
                   size_t end);
} sph_eos_type;

extern const sph_eos_type sph_eos_isothermal, sph_eos_ideal;
extern const sph_eos_type *const sph_eoses[]; /* NULL-terminated */
const sph_eos_type *sph_eos_lookup(const char *name);

#endif
