/* sph_run.h: a run of a simulation to an end time: its dump times, the
 * dumps and the energy log (through sph_output.h), the progress line's
 * calls and the interrupt (docs/physics.md 16).  It sits above both the
 * simulation (sph_sim.h: the state and its steps), which knows nothing of
 * files, and the writer (sph_output.h), which knows nothing of the loop. */
#ifndef SPH_RUN_H
#define SPH_RUN_H

#include <signal.h>

#include "sph_sim.h"

/* The most dumps one run may write (sph_dump_count). */
#define SPH_DUMPS_MAX 100000000L

/* Progress callback of sph_run: called after each dump, and between dumps
 * about once a second of wall time (before a step, so never at t_end but
 * by the final dump's call). */
typedef void (*sph_progress_fn)(const sph_sim *sim, double t_end, void *ctx);

/* Run from the current t to t_end >= t writing a dump every dump_interval
 * (counted from the current t) to `path` and the energy log beside it; the
 * first and final states are always written (only the first if t_end = t).
 * Adaptive timestep: steps are clipped so that each dump lands on its dump
 * time exactly.  Fixed timestep (par->timestep > 0): every step is the
 * timestep, and dump k is written after the first step that reaches or
 * passes its dump time t_start + k dump_interval (to a relative 1e-12), at
 * the time that step ends (the energy log's t); the step that reaches
 * t_end is shortened to end there exactly, and is followed by the final
 * dump (a dump time that only that step reaches is written at t_end too).
 * On a numerical failure the last good state is written as the final dump.
 * If *interrupt becomes non-zero (e.g. from a signal handler) the current
 * state is written and SPH_EINTR returned.  Errors are recorded in the
 * simulation's record (sph_sim_error). */
int sph_run(sph_sim *sim, double t_end, double dump_interval,
            const char *path, sph_progress_fn progress, void *ctx,
            volatile sig_atomic_t *interrupt);

/* A run spanning `span` writes dumps k = 0 ... sph_dump_count at
 * sph_dump_time after its start: every dump_interval, the last at `span`
 * exactly.  The count is -1 when it is not finite or exceeds SPH_DUMPS_MAX
 * (checked before any conversion to an integer). */
long sph_dump_count(double span, double dump_interval);
double sph_dump_time(long k, double span, double dump_interval);

/* Whether a fixed timestep dt would stall somewhere between t_start and
 * t_end (t + dt == t: below half the rounding unit of t), judged by the two
 * ends, where |t| and its rounding unit are largest.  From t = 0 the stall
 * comes at t = 2 dt / epsilon, after 9e15 steps; sph_run refuses such a
 * run before its first step. */
int sph_timestep_stalls(double dt, double t_start, double t_end);

#endif
