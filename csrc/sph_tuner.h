/* sph_tuner.h: the number of threads for each step, chosen by timing.
 *
 * Whether a second thread pays depends on N and on what else the machine
 * runs: on an idle 2-core machine two threads take a Sod step at N = 1e5 in
 * 0.6 of the time of one, but with the other core busy a step on two
 * takes about 4 times one on one (each barrier waits for a thread that the
 * scheduler has put aside; measured, docs/physics.md 13.6).  So the
 * engine times its steps.  It keeps a moving average of the step time with
 * one thread and with all it may use, each updated whenever that count is
 * used, and runs each step with the count whose average is lower.  Every
 * `period` steps it spends one step (a probe) on the other count, whose
 * average then starts again from that step; a period that ends with the
 * same choice makes the next one twice as long (from PERIOD_MIN up to PERIOD_MAX), so the losing
 * count costs less and less while nothing changes, and a choice gone wrong
 * (the machine got busy) shows in its own average within a few steps.
 *
 * A probe of more threads is taken only when the cores that they need were
 * seen free: over the last 50-200 ms of wall time, the machine's
 * core-seconds less its idle time less this process's CPU time is what
 * other processes ran, and they must leave at least half a core per extra
 * thread (one probe with the other core busy costs 3 steps' worth, so
 * probing blind made two threads allowed up to a quarter slower than one
 * there, measured).  A run starts on one thread and probes as soon as a window,
 * which may include the first evaluation, shows the cores free.  Results
 * do not depend on the thread count (bit for bit), so switching changes
 * nothing but speed.
 *
 * SPH_THREADS = n in the environment fixes the count instead: every step
 * on n threads (loops over fewer than SPH_PARALLEL_MIN particles still on
 * one), whatever OMP_NUM_THREADS and the load, nothing timed or probed.
 * It is for the tests that compare thread counts (on a busy machine the
 * tuner keeps every step on one, and they would test nothing) and for
 * timing a given count.
 */
#ifndef SPH_TUNER_H
#define SPH_TUNER_H

/* What the machine's cores did so far, in core-seconds: their idle time
 * and this process's CPU time; and how many there are. */
typedef struct {
  double idle, own;
  int cores;
} sph_cpu_usage;

/* Fills *now; 0 if the usage is unknown (the tuner then probes as if the
 * machine ran nothing else). */
typedef int (*sph_usage_clock)(sph_cpu_usage *now);

/* Linux's: /proc/uptime (idle, 10 ms units), the process CPU clock, the
 * online cores. */
int sph_cpu_usage_now(sph_cpu_usage *now);

typedef struct {
  int max;           /* threads allowed (1: nothing to tune) */
  int fixed;         /* SPH_THREADS's count, or 0: the tuner chooses */
  long period, step; /* this period's length, the step within it */
  int last_choice;   /* the better count at the end of the last period */
  int probing;       /* this step is a probe of the other count */
  double average[2]; /* moving averages of the step time: 1, max threads */
  sph_usage_clock usage;
  int known;                   /* the usage at the window's start is known */
  double window_wall;          /* wall time at the window's start */
  sph_cpu_usage window_usage;  /* and the usage */
} sph_tuner;

/* A tuner for up to `max` threads, with the machine's usage clock `usage`
 * (sph_cpu_usage_now; another for tests), its window starting at wall
 * time `now` (seconds, any origin). */
void sph_tuner_init(sph_tuner *t, int max, sph_usage_clock usage, double now);

/* The count that SPH_THREADS fixes: 0 when it is unset or empty, -1 when it
 * is not a whole number from 1 to SPH_THREADS_MAX. */
#define SPH_THREADS_MAX 1024
int sph_tuner_fixed_threads(void);

/* Every step on `threads` threads from now on (SPH_THREADS). */
void sph_tuner_fix(sph_tuner *t, int threads);

/* Threads for the next step. */
int sph_tuner_threads(const sph_tuner *t);

/* The step just taken (with sph_tuner_threads threads) took `seconds` and
 * ended at wall time `now`. */
void sph_tuner_record(sph_tuner *t, double seconds, double now);

#endif
