/* sph_tuner.c: moving averages of the step time per thread count, the
 * lower one chosen, the other probed now and then, more threads only when
 * the machine has cores to spare (see the header). */
#define _DEFAULT_SOURCE /* clock_gettime, sysconf's _SC_NPROCESSORS_ONLN */
#include "sph_tuner.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

enum { PERIOD_MIN = 16, PERIOD_MAX = 1024 };

/* The weight of the newest step in an average: about the last 4 steps. */
#define WEIGHT 0.25

/* The shortest window over which the others' use of the cores is judged:
 * five of /proc/uptime's 10 ms units, so that its error is at most 0.2 of
 * a core, well within the 0.5 between an idle core and the threshold and
 * between the threshold and a busy core (with 20 ms an idle core read as
 * half busy now and then, measured). */
#define WINDOW 0.05

/* A window older than this starts again, so that a judgement sees the
 * last 50-200 ms, not a long stretch in which the load may have changed. */
#define WINDOW_MAX (4 * WINDOW)

/* The share of a core each extra thread needs left free by the others
 * (a busy loop on the other core leaves none). */
#define FREE_PER_THREAD 0.5

/* The second number of /proc/uptime, "seconds.centiseconds", is read as
 * two integers: %lf would follow the host's locale (a decimal comma). */
int sph_cpu_usage_now(sph_cpu_usage *now) {
#if defined(__linux__) && defined(_SC_NPROCESSORS_ONLN)
  FILE *f = fopen("/proc/uptime", "r");
  unsigned long seconds, centiseconds;
  const int parsed =
      f != NULL && fscanf(f, "%*s %lu.%2lu", &seconds, &centiseconds) == 2;
  if (f != NULL) fclose(f);
  struct timespec cpu;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (!parsed || cores < 1 || clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu))
    return 0;
  now->idle = (double)seconds + 0.01 * (double)centiseconds;
  now->own = (double)cpu.tv_sec + 1e-9 * (double)cpu.tv_nsec;
  now->cores = (int)cores;
  return 1;
#else
  (void)now;
  return 0;
#endif
}

static void start_window(sph_tuner *t, double now) {
  t->window_wall = now;
  t->known = t->max > 1 && t->usage != NULL && t->usage(&t->window_usage);
}

void sph_tuner_init(sph_tuner *t, int max, sph_usage_clock usage, double now) {
  t->max = max > 1 ? max : 1;
  /* One thread first; the first period ends after one step, so that more
   * are probed as soon as a window allows. */
  t->period = 1;
  t->step = 0;
  t->last_choice = 0;
  t->probing = 0;
  t->average[0] = t->average[1] = 0.0; /* 0: not yet measured */
  t->usage = usage;
  t->fixed = 0;
  start_window(t, now);
}

int sph_tuner_fixed_threads(void) {
  const char *text = getenv("SPH_THREADS");
  if (text == NULL || *text == '\0') return 0;
  char *end;
  const long n = strtol(text, &end, 10);
  return *end == '\0' && n >= 1 && n <= SPH_THREADS_MAX ? (int)n : -1;
}

void sph_tuner_fix(sph_tuner *t, int threads) { t->fixed = threads; }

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
  if (t->fixed) return t->fixed;
  return t->max == 1 || side(t) == 0 ? 1 : t->max;
}

typedef enum { WAIT, SPARE, BUSY } cores;

/* Whether the others left the cores that more threads would use free over
 * the window that ends now; WAIT while it is shorter than WINDOW.  An
 * unknown usage counts as free.  Threads beyond the cores can use none. */
static cores spare_cores(sph_tuner *t, double now) {
  const double span = now - t->window_wall;
  if (span < WINDOW) return WAIT;
  const int known = t->known;
  const sph_cpu_usage from = t->window_usage;
  start_window(t, now);
  if (!known || !t->known) return SPARE;
  const sph_cpu_usage *to = &t->window_usage;
  const double others = to->cores * span - (to->idle - from.idle) -
                        (to->own - from.own),
               left_free = to->cores - others / span;
  const int extra = (t->max < to->cores ? t->max : to->cores) - 1;
  return left_free >= 1.0 + FREE_PER_THREAD * extra ? SPARE : BUSY;
}

/* A period ends: the choice, and the next period's length. */
static void end_period(sph_tuner *t) {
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
}

void sph_tuner_record(sph_tuner *t, double seconds, double now) {
  if (t->max == 1 || t->fixed) return;
  if (now - t->window_wall > WINDOW_MAX) start_window(t, now);
  /* A probe's count was last timed a period or more ago: its average
   * starts again from the probe. */
  double *average = &t->average[side(t)];
  *average = *average == 0.0 || t->probing
                 ? seconds
                 : (1.0 - WEIGHT) * *average + WEIGHT * seconds;
  if (t->probing) {
    t->probing = 0;
    end_period(t);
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
