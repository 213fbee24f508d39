/* sph_input.h: a reader of the TSV log (sph_output.h) for restarts: the
 * header's parameters and the last complete dump of a file.
 *
 * The header's keys set the parameters they name over the defaults of
 * sph_params_init (N, box_width, kernel, method, init, EOS, smoothlength
 * with var_smoothlength=0, timestep with adap_timestep=0, gamma, cs, alpha,
 * beta, alpha_u, eta, cfl, mass_rule, boundary, viscosity, alpha_min);
 * other keys are skipped.
 * The masses are the dump's seventh line when the header says
 * masses=per_dump, else all the header's mass= (1 if absent: the
 * original's files); alpha is the line after them when the header says
 * alphas=per_dump, which a file of a viscosity switch must.  The time of the dump is the energy log's (beside the
 * file, sph_output_energy_path) when the log holds one complete row per
 * complete dump, else rebuilt from the header as sphpy.read_tsv does:
 * start_time + min(k dump_interval, duration), k the dump's index (j dt for
 * a fixed timestep, docs/physics.md section 16).
 *
 * A last dump cut short (a truncated file, a writer killed mid-dump) is
 * dropped and the one before it read; anything else wrong (a bad header, a
 * line with the wrong count of numbers or a non-number followed by more
 * lines, no complete dump) is GSL_EINVAL with a message naming the file and
 * the line; a file that cannot be opened is GSL_EFAILED, memory GSL_ENOMEM.
 */
#ifndef SPH_INPUT_H
#define SPH_INPUT_H

#include <stddef.h>

#include "sph_error.h"
#include "sph_sim.h"

typedef struct {
  sph_params par;        /* the header's parameters over the defaults */
  double t;              /* the time of the dump */
  double start_time;     /* header: start_time (0 if absent) */
  double duration;       /* header: duration (NaN if absent) */
  double dump_interval;  /* header: dump_interval (NaN if absent) */
  size_t frames;         /* complete dumps in the file; the last is read */
  int time_from_log;     /* t is the energy log's (else the header's) */
  int per_dump_masses;   /* the header said masses=per_dump */
  int per_dump_alpha;    /* the header said alphas=per_dump */
  /* The last complete dump, par.n values each, in position order (alpha:
   * NULL without alphas=per_dump). */
  double *x, *v, *u, *h, *m, *alpha;
} sph_dump;

/* Read `path` into *dump (zeroed first; free with sph_input_free, also
 * after a failure). */
int sph_input_read(const char *path, sph_dump *dump, sph_error_record *err);

void sph_input_free(sph_dump *dump);

/* A state RHO,V,P (the riemann scene's --left, --right and header keys):
 * three finite numbers separated by commas, the whole of `text`, into
 * state[3]; 0, or -1 if `text` is not one. */
int sph_input_state(const char *text, double *state);

#endif
