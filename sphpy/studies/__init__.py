"""The studies: runs and what is measured of them, as plain data (no plotting).

    runs            one run of a study (`case`, `run_case`) and the parallel map over runs
    classification  stable / oscillating / failed, and the diagnostics against exact solutions
    sweeps          parameter sweeps into CSV tables, local or on Dask (`sphpy.sweep`)
    convergence     errors against N and the fitted order for every scene (`sphpy.convergence`)
    scenes          the scenes' own studies: the sound wave's order, errors, the switches' peak alpha
    stability       the stability maps' runs
    work_precision  error against cost, the Pareto front and its winners
    kernels         the kernel study, the pairing of a perturbed lattice, the lattice bias table
    switches        the leapfrog and viscosity-switch measurements
    density_timing  the report's Figure 2 timing
"""
