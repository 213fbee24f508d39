"""The viscosity switches of the numpy twin (csrc/sph_switch.c; docs/physics.md sections
7.2-7.4, 11.4): `viscosity` "fixed" (one alpha), "mm97" (J. P. Morris & J. J. Monaghan,
J. Comput. Phys. 136 (1997) 41, with the source of S. Rosswog et al., A&A 360 (2000) 171) or
"cd10" (L. Cullen & W. Dehnen, MNRAS 408 (2010) 669, eqs. 13-16 in 1D); the names are
registry.VISCOSITIES.

Under a switch alpha_a is state in [alpha_min, alpha_max], the pairs use
alpha_ab = (alpha_a + alpha_b)/2, and with
    (div v)_a = -(1/(Omega_a rho_a)) sum_b m_b v_ab W'_ab(h_a)
(from forces.py, which makes the pair sums, as csrc/sph_forces.c does):
    mm97: d alpha/dt = -(alpha - alpha_min) 0.1 c/h + max(-div v, 0)(alpha_max - alpha);
    cd10: A = max(-(div a - (div v)^2), 0) (div a as div v with the accelerations),
          vsig_a = max(c_a, max_b [(c_a + c_b)/2 - min(0, v_ab rhat_ab)]), H = R h,
          target = max(alpha_max H^2 A/(vsig^2 + H^2 A), alpha_min),
          d alpha/dt = (target - alpha) 0.1 vsig/H where alpha > target, else 0,
          and alpha raised to the target at the end of every step.
Every update of alpha is clamped into [alpha_min, alpha_max].
"""

import numpy as np

MM97_L = 0.1     # 7.3: tau = h / (l c)
CD10_L = 0.05    # 7.4: tau = H / (2 l vsig)


def rates(sim, div_v, cd10=None):
    """d alpha/dt of the switch (docs/physics.md 7.3, 7.4) and, under cd10, the target of
    its rise, from this evaluation's (div v) and, under cd10, the sums of forces.cd10 over
    its pair set with its accelerations."""
    alpha, h, c = sim.alpha, sim.h, sim.c
    alpha_min, alpha_max = sim.alpha_min, sim.alpha_max
    if sim.viscosity == "mm97":
        # 7.3: -(alpha - alpha_min)/tau + max(-div v, 0)(alpha_max - alpha), 1/tau = l c/h
        # (0 for c = 0: no decay)
        sim.dalphadt = (-(alpha - alpha_min) * (MM97_L * c / h)
                        + np.maximum(-div_v, 0.0) * (alpha_max - alpha))
        return
    # cd10 (7.4)
    accel_sum, vsig = cd10
    div_a = -accel_sum / (sim.omega * sim.rho)
    A = np.maximum(-(div_a - div_v * div_v), 0.0)
    H = sim.kernel.support * h
    H2A = H * H * A
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha_loc = np.where(A > 0.0, alpha_max * H2A / (vsig * vsig + H2A), 0.0)
    target = np.maximum(alpha_loc, alpha_min)
    inv_tau = 2.0 * CD10_L * vsig / H                 # 0 for a cold gas at rest
    sim.dalphadt = np.where(alpha > target, (target - alpha) * inv_tau, 0.0)
    sim.alpha_target = target


def clamp(sim, alpha):
    """alpha into [alpha_min, alpha_max] (7.2): min(max(alpha, alpha_min), alpha_max). A NaN
    stays NaN, so that the check of the state (15.2) names it."""
    return np.minimum(np.maximum(alpha, sim.alpha_min), sim.alpha_max)


def raise_alpha(sim):
    """cd10's instantaneous rise (7.4): alpha raised to the target of the last evaluation where
    that is higher, clamped."""
    sim.alpha = clamp(sim, np.maximum(sim.alpha, sim.alpha_target))
