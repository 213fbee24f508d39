/* sph_tuner.c: moving averages of the step time per thread count, the
 * lower one chosen, the other probed now and then (see the header). */
#include "sph_tuner.h"

/* One probe step per period: with the other core busy a step on two threads
 * took 4 times one on one thread (N = 1e5), so each probe step costs three;
 * two per period made two threads 18% slower than one there, one makes them
 * 7.5% slower (leapfrog, N = 1e5, 200 steps, medians of 4 interleaved). */
enum { PROBE = 1, PERIOD_MIN = 16, PERIOD_MAX = 1024 };

/* The weight of the newest step in an average: about the last 4 steps. */
#define WEIGHT 0.25

void sph_tuner_init(sph_tuner *t, int max) {
  t->max = max > 1 ? max : 1;
  t->period = PERIOD_MIN;
  t->step = 0;
  t->last_choice = 1;
  t->average[0] = t->average[1] = 0.0; /* unknown: both get tried first */
}

/* 0 (one thread) or 1 (max): the lower average; an unknown one first. */
static int better(const sph_tuner *t) {
  if (t->average[1] == 0.0) return 1;
  if (t->average[0] == 0.0) return 0;
  return t->average[1] < t->average[0];
}

/* The count this step uses: the probe of the worse one, else the better. */
static int side(const sph_tuner *t) {
  const int b = better(t);
  return t->step < PROBE ? !b : b;
}

int sph_tuner_threads(const sph_tuner *t) {
  return t->max == 1 || side(t) == 0 ? 1 : t->max;
}

void sph_tuner_record(sph_tuner *t, double seconds) {
  if (t->max == 1) return;
  double *average = &t->average[side(t)];
  *average = *average == 0.0 ? seconds
                             : (1.0 - WEIGHT) * *average + WEIGHT * seconds;
  if (++t->step < t->period) return;
  const int choice = better(t);
  t->period = choice == t->last_choice && t->period < PERIOD_MAX
                  ? 2 * t->period : PERIOD_MIN;
  t->last_choice = choice;
  t->step = 0;
}
