/* sph_run.c: the run loop (see the header): the simulation's steps between
 * dump times, a dump through the writer at each, and the progress calls.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "sph_run.h"
#include "sph_error.h"
#include "sph_output.h"

#include <math.h>
#include <time.h>

/* Wall time between progress calls that no dump makes: a second, so that a
 * run with few dumps still shows that it moves. */
#define PROGRESS_SECONDS 1.0

long sph_dump_count(double span, double dump_interval) {
  const double k = ceil(span / dump_interval * (1.0 - 1e-12));
  if (!(k <= (double)SPH_DUMPS_MAX)) return -1; /* also NaN */
  if (span == 0.0) return 0;
  return k < 1.0 ? 1 : (long)k;
}

double sph_dump_time(long k, double span, double dump_interval) {
  return k >= sph_dump_count(span, dump_interval) ? span
                                                  : (double)k * dump_interval;
}

int sph_timestep_stalls(double dt, double t_start, double t_end) {
  /* The last t before t_end: a step from there is not clipped if dt is
   * below its rounding unit. */
  const double t_last = nextafter(t_end, t_start);
  return t_end > t_start && (t_start + dt == t_start || t_last + dt == t_last);
}

/* Seconds on the monotonic clock (any origin). */
static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* When the progress line is due between dumps.  Read every step, the clock
 * cost 50 ns a step, 0.7% of a step of 50 particles (8 us); a fixed stride
 * would leave the line still for seconds where a step takes tens of ms
 * (1e5 particles).  So it is read every `stride` steps, the stride doubled
 * while that many steps take under a hundredth of the period and halved
 * when they take over a tenth: some 40 reads a second. */
typedef struct {
  double shown, read; /* wall times of the last line and the last read */
  long stride, left;  /* steps between reads, and to the next */
} progress_timer;

static progress_timer progress_start(void) {
  const double wall = now();
  return (progress_timer){wall, wall, 1, 1};
}

static int progress_due(progress_timer *c) {
  if (--c->left > 0) return 0;
  const double wall = now(), since = wall - c->read;
  if (since < 0.01 * PROGRESS_SECONDS) c->stride *= 2;
  else if (since > 0.1 * PROGRESS_SECONDS && c->stride > 1) c->stride /= 2;
  c->read = wall;
  c->left = c->stride;
  if (wall - c->shown < PROGRESS_SECONDS) return 0;
  c->shown = wall;
  return 1;
}

/* A fixed timestep dt: the run's step j (counted from its start, 1 ...)
 * ends at t_start + j dt, to a relative 1e-12 (the rounding guard of
 * sph_dump_count), past `offset` (a dump time or the run's span, measured
 * from its start).  docs/physics.md section 16. */
static int fixed_reaches(long j, double dt, double offset) {
  return (double)j * dt >= offset * (1.0 - 1e-12);
}

/* One step of a run to t_end: the adaptive one (clipped to t_dump), or with
 * a fixed timestep, dt exactly, except the step that reaches the run's span
 * (or would pass t_end), which ends at t_end exactly. */
static int run_step(sph_sim *sim, long j, double span, double t_dump,
                    double t_end) {
  const double fixed = sph_sim_params(sim)->timestep;
  double dt;
  if (fixed > 0.0) {
    const double step =
        fixed_reaches(j, fixed, span) ? t_end - sph_sim_t(sim) : fixed;
    return sph_sim_step(sim, step, t_end, &dt);
  }
  return sph_sim_step(sim, 0.0, t_dump, &dt);
}

/* The run's checks before anything is written. */
static int check_run(sph_sim *sim, double t_end, double dump_interval) {
  sph_error_record *err = sph_sim_error_record(sim);
  const double t_start = sph_sim_t(sim), fixed = sph_sim_params(sim)->timestep;
  if (!(isfinite(t_end) && t_end >= t_start))
    return sph_error(err, GSL_EINVAL,
                     "invalid end time = %.17g: must be finite and >= t",
                     t_end);
  if (!(isfinite(dump_interval) && dump_interval > 0.0))
    return sph_error(err, GSL_EINVAL,
                     "invalid dump interval = %.17g: must be finite and > 0",
                     dump_interval);
  const double span = t_end - t_start;
  if (sph_dump_count(span, dump_interval) < 0)
    return sph_error(err, GSL_EINVAL,
                     "invalid duration %.17g and dump interval %.17g: more "
                     "than %ld dumps", span, dump_interval, SPH_DUMPS_MAX);
  if (fixed > 0.0 && sph_timestep_stalls(fixed, t_start, t_end))
    return sph_error(err, GSL_EINVAL,
                     "invalid timestep = %.17g: too small to go from t = "
                     "%.17g to %.17g (t + dt == t on the way)",
                     fixed, t_start, t_end);
  return GSL_SUCCESS;
}

int sph_run(sph_sim *sim, double t_end, double dump_interval,
            const char *path, sph_progress_fn progress, void *ctx,
            volatile sig_atomic_t *interrupt) {
  sph_error_record *err = sph_sim_error_record(sim);
  sph_error_clear(err);
  int status = check_run(sim, t_end, dump_interval);
  if (status) return status;
  const double t_start = sph_sim_t(sim), span = t_end - t_start;
  const double fixed = sph_sim_params(sim)->timestep;
  const long dumps = sph_dump_count(span, dump_interval);
  sph_output *out;
  status = sph_output_open(&out, sim, path, t_end, dump_interval);
  if (status) return status;
  status = sph_output_write(out, sim);
  progress_timer timer = progress_start();
  long j = 0; /* steps of this run */
  for (long k = 1; k <= dumps && !status; k++) {
    const double offset = sph_dump_time(k, span, dump_interval);
    const double t_dump = k == dumps ? t_end : t_start + offset;
    /* Adaptive: until t_dump, which the steps are clipped to.  Fixed dt:
     * until the first step at or past the dump time (t_end for the last). */
    while (!status && sph_sim_t(sim) < t_end &&
           (fixed > 0.0 ? k == dumps || !fixed_reaches(j, fixed, offset)
                        : sph_sim_t(sim) < t_dump)) {
      if (interrupt != NULL && *interrupt) {
        status = sph_error(err, SPH_EINTR, "interrupted at t = %.17g",
                           sph_sim_t(sim));
        break;
      }
      if (progress != NULL && progress_due(&timer))
        progress(sim, t_end, ctx);
      status = run_step(sim, j + 1, span, t_dump, t_end);
      if (!status) j++;
    }
    /* The last good state is the final dump of a run that fails; the write
     * must not replace the record of the failure. */
    const sph_error_record failure = *err;
    int written = sph_output_write(out, sim);
    if (status) *err = failure;
    else status = written;
    if (progress != NULL) {
      progress(sim, t_end, ctx);
      timer.shown = now();
    }
  }
  const sph_error_record failure = *err;
  int closed = sph_output_close(out);
  if (status) *err = failure;
  return status ? status : closed;
}
