/* bench/steps.c: the step loop alone, for profilers (perf, callgrind) and
 * bench/run.py: the Sod shock tube (ideal gas, gamma 1.4, eta 1.2, variable
 * h), 3 untimed steps, then STEPS timed ones; prints one JSON line with the
 * CPU and wall nanoseconds per particle per step, the kernel sums per h
 * solve in the timed steps (the set-up's solve from scratch left out), the
 * steps' simulated time, the bytes per particle the library allocates
 * (sph_sim_memory), the process's peak resident memory per particle and
 * the version of the density and pair walks that ran (sph_walks_version).
 *
 *   build/bench_steps N INTEGRATOR KERNEL STEPS
 */
#define _DEFAULT_SOURCE /* getrusage, clock_gettime */
#include "sph.h"
#include "sph_kernel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double seconds(clockid_t clock) {
  struct timespec ts;
  clock_gettime(clock, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s N INTEGRATOR KERNEL STEPS\n", argv[0]);
    return 2;
  }
  sph_params par;
  sph_params_init(&par);
  par.n = strtoul(argv[1], NULL, 10);
  strcpy(par.eos, "ideal");
  par.gamma = 1.4;
  par.eta = 1.2;
  snprintf(par.integrator, sizeof par.integrator, "%s", argv[2]);
  snprintf(par.kernel, sizeof par.kernel, "%s", argv[3]);
  const long steps = atol(argv[4]);
  sph_error_record err;
  sph_sim *sim;
  if (sph_sim_alloc(&sim, &par, &err)) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  double dt;
  for (int k = 0; k < 3; k++)
    if (sph_sim_step(sim, 0.0, INFINITY, &dt)) goto failed;
  unsigned long sums0, solves0, sums, solves;
  sph_sim_h_counts(sim, &sums0, &solves0);
  const double t0 = sph_sim_t(sim), cpu0 = seconds(CLOCK_PROCESS_CPUTIME_ID),
               wall0 = seconds(CLOCK_MONOTONIC);
  for (long k = 0; k < steps; k++)
    if (sph_sim_step(sim, 0.0, INFINITY, &dt)) goto failed;
  const double cpu = seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0,
               wall = seconds(CLOCK_MONOTONIC) - wall0,
               per = 1e9 / ((double)steps * (double)par.n);
  sph_sim_h_counts(sim, &sums, &solves);
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  const double n = (double)par.n;
  printf("{\"n\": %zu, \"integrator\": \"%s\", \"kernel\": \"%s\", "
         "\"threads\": %d, \"steps\": %ld, \"cpu_ns\": %.4g, "
         "\"wall_ns\": %.4g, \"h_sums_per_solve\": %.4g, "
         "\"simulated\": %.6g, \"engine_bytes\": %.4g, "
         "\"peak_rss_bytes\": %.4g, \"walks\": \"%s\"}\n",
         par.n, par.integrator, par.kernel, sph_sim_threads(sim), steps,
         cpu * per, wall * per,
         (double)(sums - sums0) / (double)(solves - solves0),
         sph_sim_t(sim) - t0, sph_sim_memory(&par) / n,
         (double)usage.ru_maxrss * 1024.0 / n, sph_walks_version());
  sph_sim_free(sim);
  return 0;
failed:
  fprintf(stderr, "%s\n", sph_sim_error(sim)->message);
  sph_sim_free(sim);
  return 1;
}
