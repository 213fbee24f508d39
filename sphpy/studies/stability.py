"""The stability maps' runs (figures/stability_cfl.png, stability_viscosity.png).

cfl x N for every integrator, and alpha x beta, on Sod and the ideal colliding streams; each run
classified by `sphpy.studies.classification`.
"""

from __future__ import annotations

from ..engine.simulation import INTEGRATORS
from .runs import case


def stability_cfl_cases(quick):
    """cfl x N for every integrator, Sod and the ideal streams (report defaults otherwise)."""
    if quick:
        cfls = [0.05, 0.25, 0.5, 1.0, 2.0]
        ns = {"shock_tube": [90, 180], "colliding_streams": [100, 200]}
    else:
        cfls = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.25, 1.5, 2.0]
        ns = {"shock_tube": [90, 180, 360, 720, 1440], "colliding_streams": [50, 100, 200, 300, 600]}
    out = []
    for scene in ("shock_tube", "colliding_streams"):
        for integ in INTEGRATORS:
            for n in ns[scene]:
                for cfl in cfls:
                    out.append(case(scene, n, integrator=integ, cfl=cfl,
                                    every_step=True, max_steps_factor=20))
    return out, dict(cfl=cfls, n=ns)


def stability_viscosity_cases(quick):
    """alpha x beta (down to 0) for every integrator at cfl 0.25, Sod N=360 and streams N=300."""
    if quick:
        alphas = [0.0, 0.2, 1.0, 5.0]
        betas = [0.0, 2.0, 10.0]
    else:
        alphas = [0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 2.0, 3.0, 5.0]
        betas = [0.0, 0.5, 1.0, 2.0, 5.0, 10.0]
    ns = {"shock_tube": 360, "colliding_streams": 300}
    out = []
    for scene in ("shock_tube", "colliding_streams"):
        for integ in INTEGRATORS:
            for alpha in alphas:
                for beta in betas:
                    out.append(case(scene, ns[scene], integrator=integ, alpha=alpha, beta=beta,
                                    every_step=True, max_steps_factor=20))
    return out, dict(alpha=alphas, beta=betas, n=ns)
