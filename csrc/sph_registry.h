/* sph_registry.h: the names of every registry (kernels, integrators, EOS,
 * scenes, mass rules, boundaries, viscosity switches), the one list the binary's options, its usage text
 * and the Python validation take theirs from. */
#ifndef SPH_REGISTRY_H
#define SPH_REGISTRY_H

#include <stddef.h>

typedef enum {
  SPH_REGISTRY_KERNELS,
  SPH_REGISTRY_INTEGRATORS,
  SPH_REGISTRY_EOSES,
  SPH_REGISTRY_SCENES,
  SPH_REGISTRY_MASS_RULES,
  SPH_REGISTRY_BOUNDARIES,
  SPH_REGISTRY_VISCOSITIES
} sph_registry;

/* The viscosity switches (docs/physics.md 7.2-7.4), in the order of
 * sph_viscosity_id (sph_switch.h); NULL-terminated. */
extern const char *const sph_viscosities[];

/* The name of entry i of registry r, or NULL past its end. */
const char *sph_registry_name(sph_registry r, size_t i);

/* The entry of a NULL-terminated list of names equal to `name`, or NULL. */
const char *sph_registry_find(const char *const *names, const char *name);

#endif
