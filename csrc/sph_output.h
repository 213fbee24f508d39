/* sph_output.h: the TSV log of the 2022 report and the energy log.
 *
 * Line 1: tab-separated key=value pairs (N, var_smoothlength, adap_timestep,
 * duration, box_width, dump_interval, kernel, method, init, EOS, then
 * smoothlength / timestep / gamma where they apply, then mass, cs, alpha,
 * beta, alpha_u, eta, cfl, mass_rule, boundary, viscosity, alpha_min, then
 * start_time for a run that does not start at t = 0, then masses=per_dump
 * and alphas=per_dump, see below).  `duration` is the time the run spans, so that readers that
 * rebuild the dump times from 0 (the original's plot.py) see the right
 * intervals; the times themselves are start_time + k dump_interval.  Then per
 * dump six lines, x, rho, v, u, h, P, each the n particles in position
 * order, tab-separated, at full precision, and a seventh line, the masses m,
 * when they are not all equal (the header then ends with masses=per_dump;
 * its mass= is the first particle's, the only one when they are equal, so
 * equal-mass files are the original's six lines per dump), and after it,
 * under a viscosity switch, a line of each particle's alpha (the header
 * then ends with alphas=per_dump).  The energy log (path rule:
 * sph_output_energy_path) has a header line and one row per dump: t, steps,
 * dt, kinetic, internal, total, momentum.
 */
#ifndef SPH_OUTPUT_H
#define SPH_OUTPUT_H

#include <stddef.h>
#include "sph_sim.h"

typedef struct sph_output sph_output;

/* Open `path` and its energy log for a run of `sim` from its current time
 * to t_end, and write their headers; nothing is created if either cannot be
 * opened.  Errors are recorded in the simulation's record. */
int sph_output_open(sph_output **out, sph_sim *sim, const char *path,
                    double t_end, double dump_interval);

/* Write the current state as one dump.  A dump is written whole or not at
 * all: if a write fails, both files are cut back to where the dump began. */
int sph_output_write(sph_output *out, const sph_sim *sim);

/* Close both files; the status says whether everything reached the disk. */
int sph_output_close(sph_output *out);

/* The length of `path` without its extension: the extension starts at the
 * last '.' of the file name that follows some other character of it, so a
 * name's leading dots are not one ("a/.hidden" has none).  The rule of
 * Python's os.path.splitext, which the numpy twin's writer uses. */
size_t sph_output_stem(const char *path);

/* The energy log's path for `path` into buf: the extension replaced by
 * ".ev", or ".ev" appended when the extension is ".ev" already (the log must
 * never be the TSV file itself).  GSL_EINVAL (recorded) if it won't fit. */
int sph_output_energy_path(const char *path, char *buf, size_t size,
                           sph_error_record *err);

#endif
