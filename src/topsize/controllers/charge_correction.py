"""The charge correction of the hybrids' charge-sustaining rule controllers (power split, P2, two-motor,
power follower): proportional and integral in the charge error against a target that falls with speed::

    e = max(soc_target - soc_per_v2 v^2, soc_low) - SOC
    I <- min(max(I + e, -B), B),                 B = integral_time_s (soc_high - soc_low)
    P_correction = charge_w_per_soc (e + I / integral_time_s)

``charge_w_per_soc`` is the battery's energy over ``charge_time_s`` (the power that restores the target
in that time); ``soc_per_v2 = kinetic_share m / (2 E_battery)`` leaves room for the share of the kinetic
energy that braking will return (the room-for-regeneration rule), ``m`` the vehicle's mass with its
powertrain; ``I`` sums ``e`` over the 1 s steps and covers the electrical path's losses, which a
proportional correction alone leaves as a steady discharge.
"""

from __future__ import annotations

import numpy as np

from topsize.components.base import inlined


@inlined
def charge_correction(r, integral, obs):
    """(the correction's power, the new integral) at the observed charge and speed."""
    bound = r.integral_time_s * (r.soc_high - r.soc_low)
    error = max(r.soc_target - r.soc_per_v2 * obs.speed_mps * obs.speed_mps, r.soc_low) - obs.soc
    integral = min(max(integral + error, -bound), bound)
    return r.charge_w_per_soc * (error + integral / r.integral_time_s), integral


def correction_terms(settings, ctx, prepared: dict, battery: str) -> dict:
    """The record fields :func:`charge_correction` reads, from the settings (``soc_target``, ``soc_low``,
    ``soc_high``, ``charge_time_s``, ``integral_time_s``, ``kinetic_share``) and the battery placed at
    ``battery`` (its size in kWh)."""
    battery_j = prepared[battery].size * 3.6e6
    mass_kg = ctx.vehicle.glider_kg + ctx.vehicle.payload_kg + sum(p.mass_kg for p in prepared.values())
    with np.errstate(divide="ignore"):   # a design without a battery is invalid: its infinite term is never read
        soc_per_v2 = settings.kinetic_share * 0.5 * mass_kg / battery_j
    return dict(soc_target=settings.soc_target, soc_low=settings.soc_low, soc_high=settings.soc_high,
                charge_w_per_soc=battery_j / settings.charge_time_s, integral_time_s=settings.integral_time_s,
                soc_per_v2=soc_per_v2)
