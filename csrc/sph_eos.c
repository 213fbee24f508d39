/* sph_eos.c: isothermal P = cs^2 rho, c = cs; ideal gas P = (gamma - 1) rho u,
 * c = sqrt(gamma P / rho) (Price 2012, JCP 231, 759, section 3.2). */
#include "sph_eos.h"

#include <math.h>
#include <string.h>

static void isothermal_pressure(sph_particles *p, const sph_eos_params *par,
                                size_t begin, size_t end) {
  const double c2 = par->cs * par->cs;
  for (size_t a = begin; a < end; a++) {
    p->P->data[a] = c2 * p->rho->data[a];
    p->c->data[a] = par->cs;
  }
}

static void ideal_pressure(sph_particles *p, const sph_eos_params *par,
                           size_t begin, size_t end) {
  for (size_t a = begin; a < end; a++) {
    double P = (par->gamma - 1.0) * p->rho->data[a] * p->u->data[a];
    p->P->data[a] = P;
    p->c->data[a] = sqrt(par->gamma * P / p->rho->data[a]);
  }
}

const sph_eos_type sph_eos_isothermal = {
    .name = "isothermal",
    .doc = "P = cs^2 rho; u is carried unchanged",
    .evolves_energy = 0,
    .pressure = isothermal_pressure,
};

const sph_eos_type sph_eos_ideal = {
    .name = "ideal",
    .doc = "P = (gamma - 1) rho u; du/dt from the energy equation",
    .evolves_energy = 1,
    .pressure = ideal_pressure,
};

const sph_eos_type *const sph_eoses[] = {&sph_eos_isothermal, &sph_eos_ideal,
                                         NULL};

const sph_eos_type *sph_eos_lookup(const char *name) {
  for (size_t i = 0; sph_eoses[i] != NULL; i++)
    if (strcmp(sph_eoses[i]->name, name) == 0) return sph_eoses[i];
  return NULL;
}
