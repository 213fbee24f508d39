/* sph_tuner.h: the number of threads for each step, chosen by timing.
 *
 * Whether a second thread pays depends on N and on what else the machine
 * runs: on an idle 2-core machine two threads take a Sod step at N = 1e5 in
 * 0.6 of the time of one, but with the other core busy a step on two
 * takes about 4 times one on one (each barrier waits for a thread that the
 * scheduler has put aside; measured, docs/physics.md section 13.6).  So the
 * engine times its steps.  It keeps a moving average of the step time with
 * one thread and with all it may use, each updated whenever that count is
 * used, and runs each step with the count whose average is lower.  Every
 * `period` steps it spends one step (a probe) on the other count to
 * refresh its average; a period that ends with the same choice makes the
 * next one twice as long (from PERIOD_MIN up to PERIOD_MAX), so the losing
 * count costs less and less while nothing changes, and a choice gone wrong
 * (the machine got busy) shows in its own average within a few steps.
 *
 * A probe of more threads is taken only when the machine's other cores
 * were seen idle (at least half of the cores the extra threads need, over
 * a window of at least WINDOW seconds of wall time): one probe with the
 * other core busy costs 3 steps' worth, so probing blind made two threads
 * allowed 6-20% slower than one there.  The first run starts on one thread
 * and probes as soon as a window shows the cores free.  Results do not
 * depend on the thread count (bit for bit), so switching changes nothing
 * but speed.
 */
#ifndef SPH_TUNER_H
#define SPH_TUNER_H

/* The machine's idle time so far, summed over its cores, in seconds (NaN
 * if unknown: the tuner then probes regardless). */
typedef double (*sph_idle_clock)(void);

/* Linux's, from /proc/uptime (10 ms resolution). */
double sph_idle_seconds(void);

typedef struct {
  int max;           /* threads allowed (1: nothing to tune) */
  long period, step; /* this period's length, the step within it */
  int last_choice;   /* the better count at the end of the last period */
  int probing;       /* this step is a probe of the other count */
  double average[2]; /* moving averages of the step time: 1, max threads */
  sph_idle_clock idle;
  double window_wall, window_idle; /* wall and idle time at the window's start */
} sph_tuner;

/* A tuner for up to `max` threads, with the machine's idle clock `idle`
 * (sph_idle_seconds; another for tests), its window starting at wall
 * time `now` (seconds, any origin). */
void sph_tuner_init(sph_tuner *t, int max, sph_idle_clock idle, double now);

/* Threads for the next step. */
int sph_tuner_threads(const sph_tuner *t);

/* The step just taken (with sph_tuner_threads threads) took `seconds` and
 * ended at wall time `now`. */
void sph_tuner_record(sph_tuner *t, double seconds, double now);

#endif
