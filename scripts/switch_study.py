#!/usr/bin/env python3
"""The measurements of the leapfrog and viscosity-switch issue, printed as
tables (sphpy/studies/switches.py: sod_switch_table, sound_wave_damping,
best_configuration_search).  Run with one thread for timings:

    OMP_NUM_THREADS=1 .venv/bin/python scripts/switch_study.py [sod] [wave] [search]

(all three without arguments; the search takes a few minutes).
"""
import sys

from sphpy.engine.simulation import VISCOSITIES
from sphpy.studies.switches import best_configuration_search, sod_switch_table, sound_wave_damping


def sod():
    # rk2 and leapfrog timed over 5 interleaved rounds; euler (cfl 0.05, 5x the steps)
    # once.
    rows = sod_switch_table(integrators=("rk2", "leapfrog"), rounds=5)
    rows += sod_switch_table(integrators=("euler",), rounds=1)
    print("Sod gamma 1.4, t = 0.2, cubic spline, eta 1.2, lattice masses (medians)")
    print(f"{'N':>5} {'integrator':>9} {'viscosity':>9} {'L1(rho)':>10} {'blip':>9} "
          f"{'wall s':>8} {'cpu s':>8} {'steps':>6}")
    for r in rows:
        print(f"{r['n']:>5} {r['integrator']:>9} {r['viscosity']:>9} {r['l1']:>10.4e} "
              f"{r['blip']:>9.3e} {r['wall_time']:>8.4f} {r['cpu_time']:>8.4f} {r['steps']:>6}")
    by = {(r["n"], r["integrator"], r["viscosity"]): r for r in rows}
    for (n, integrator, viscosity), r in by.items():
        if integrator == "leapfrog":
            ref = by[(n, "rk2", viscosity)]
            print(f"N = {n} {viscosity}: leapfrog/rk2 L1 {r['l1'] / ref['l1']:.3f}, "
                  f"wall time {r['wall_time'] / ref['wall_time']:.3f}, "
                  f"cpu time {r['cpu_time'] / ref['cpu_time']:.3f}")


def wave():
    print("sound wave, N = 128, A = 1e-4, beta 2, alpha_max 1, ideal gas (gamma 5/3), "
          "amplitude lost per period between periods 3 and 8")
    for integrator in ("rk2", "leapfrog"):
        fixed = None
        for viscosity in VISCOSITIES:
            r = sound_wave_damping(viscosity, integrator)
            fixed = fixed or r["loss_per_period"]
            print(f"{integrator:>9} {viscosity:>6}: loss/period {r['loss_per_period']:.3e} "
                  f"(fixed / this {fixed / r['loss_per_period']:6.2f}), mean alpha "
                  f"{r['mean_alpha'][0]:.4f} -> {r['mean_alpha'][1]:.4f}, "
                  f"{r['wall_time']:.2f} s")


def search():
    result = best_configuration_search()
    print("search, stage 1 (leapfrog, N = 450), the best 12 of", len(result["first"]))
    for r in result["first"][:12]:
        print(f"{r['kernel']:>13} eta {r['eta']:.1f} {r['mass']:>8} {r['viscosity']:>6}: "
              f"L1 {r['l1']:.3e}")
    print("stage 2: Sod L1 at N = 450, 1800 and wall / cpu time (medians of 3)")
    for r in result["best"]:
        print(f"{r['kernel']:>13} eta {r['eta']:.1f} {r['mass']:>8} {r['integrator']:>9} "
              f"{r['viscosity']:>6}: L1 {r['l1_450']:.3e} {r['l1_1800']:.3e}  wall "
              f"{r['wall_time_450']:.4f} {r['wall_time_1800']:.4f} s  cpu "
              f"{r['cpu_time_450']:.4f} {r['cpu_time_1800']:.4f} s")


if __name__ == "__main__":
    for name in sys.argv[1:] or ("sod", "wave", "search"):
        {"sod": sod, "wave": wave, "search": search}[name]()
