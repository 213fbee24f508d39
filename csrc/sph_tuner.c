/* sph_tuner.c: moving averages of the step time per thread count, the
 * lower one chosen, the other probed now and then, more threads only when
 * the machine has cores to spare (see the header). */
#include "sph_tuner.h"

#include <math.h>
#include <stdio.h>

enum { PERIOD_MIN = 16, PERIOD_MAX = 1024 };

/* The weight of the newest step in an average: about the last 4 steps. */
#define WEIGHT 0.25

/* The shortest window over which the cores' idle time is judged: five of
 * /proc/uptime's 10 ms units, so that an idle core shows at least 40 ms
 * of the 25 ms that half a core needs, and a busy one at most 10 (with
 * 20 ms an idle core read 10 ms now and then, measured). */
#define WINDOW 0.05

/* Idle cores needed per extra thread: the second thread gets its core
 * about half the time at least (a busy loop on the other core leaves it
 * none: its idle time is then 0). */
#define IDLE_PER_THREAD 0.5

double sph_idle_seconds(void) {
  FILE *f = fopen("/proc/uptime", "r");
  double up, idle;
  const int read = f != NULL && fscanf(f, "%lf %lf", &up, &idle) == 2;
  if (f != NULL) fclose(f);
  return read ? idle : NAN;
}

static void start_window(sph_tuner *t, double now) {
  t->window_wall = now;
  t->window_idle = t->idle != NULL ? t->idle() : NAN;
}

void sph_tuner_init(sph_tuner *t, int max, sph_idle_clock idle, double now) {
  t->max = max > 1 ? max : 1;
  /* One thread first; the first period ends after one step, so that more
   * are probed as soon as a window allows. */
  t->period = 1;
  t->step = 0;
  t->last_choice = 0;
  t->probing = 0;
  t->average[0] = t->average[1] = 0.0; /* 0: not yet measured */
  t->idle = idle;
  start_window(t, now);
}

/* 0 (one thread) or 1 (max): the lower average; one thread until both are
 * known. */
static int better(const sph_tuner *t) {
  if (t->average[0] == 0.0 || t->average[1] == 0.0) return 0;
  return t->average[1] < t->average[0];
}

/* The count this step uses. */
static int side(const sph_tuner *t) {
  const int b = better(t);
  return t->probing ? !b : b;
}

int sph_tuner_threads(const sph_tuner *t) {
  return t->max == 1 || side(t) == 0 ? 1 : t->max;
}

typedef enum { WAIT, SPARE, BUSY } cores;

/* Whether the cores that more threads would use were idle over the window
 * that ends now; WAIT while it is shorter than WINDOW.  An unknown idle
 * clock counts as spare (probe as if nothing else ran). */
static cores spare_cores(sph_tuner *t, double now) {
  const double span = now - t->window_wall;
  if (span < WINDOW) return WAIT;
  const double idle_from = t->window_idle;
  start_window(t, now);
  const double idle = t->window_idle - idle_from;
  if (isnan(idle)) return SPARE;
  return idle >= IDLE_PER_THREAD * (t->max - 1) * span ? SPARE : BUSY;
}

/* A period ends: the choice, and the next period's length. */
static void end_period(sph_tuner *t, double now) {
  const int choice = better(t);
  if (choice != t->last_choice) {
    t->period = PERIOD_MIN;
  } else {
    t->period = 2 * t->period;
    if (t->period < PERIOD_MIN) t->period = PERIOD_MIN;
    if (t->period > PERIOD_MAX) t->period = PERIOD_MAX;
  }
  t->last_choice = choice;
  t->step = 0;
  start_window(t, now); /* a probe on the other cores is not their load */
}

void sph_tuner_record(sph_tuner *t, double seconds, double now) {
  if (t->max == 1) return;
  double *average = &t->average[side(t)];
  *average = *average == 0.0 ? seconds
                             : (1.0 - WEIGHT) * *average + WEIGHT * seconds;
  if (t->probing) {
    t->probing = 0;
    end_period(t, now);
    return;
  }
  if (++t->step < t->period) return;
  if (better(t) == 1) { /* a probe of one thread never waits for cores */
    t->probing = 1;
    return;
  }
  switch (spare_cores(t, now)) {
    case WAIT: return; /* asked again after the next step */
    case SPARE: t->probing = 1; return;
    case BUSY: /* no probe; the cores are looked at again in PERIOD_MIN steps */
      t->period = PERIOD_MIN;
      t->step = 0;
      return;
  }
}
