"""Flywheel energy storage with a CVT and clutch on the final drive (section 3.2.3, Flybrid).

    E_f = 1/2 J omega^2                                    (3-32)
    E_loss = [T_loss omega_f + P_f (1 - eta_CVT)] t_s     (3-34)
    E^t = E^(t-1) - E_loss - P_f t_s                       (3-35, with the power delivered)

The rotor reaches ``E_max`` at 64 000 rpm, which fixes ``J = 2 E_max / omega_max^2`` (the thesis sizes
the capacity by the outer radius, equation 3-33). The CVT's ratio spread limits the rotor to
``min_speed_share`` (0.5) of its top speed, so a quarter of ``E_max`` is never usable; the rotor starts
at that minimum. CVT efficiency 0.85 (thesis). Flybrid's bearing-loss table is not public: we use a
drag torque growing from half to all of ``bearing_loss_nm_per_400kj`` over the speed range, scaled with
capacity (about 200 W at full speed for a 400 kJ rotor, some 3 % of its energy per minute). Power
limit: 60 kW for 400 kJ (Flybrid's KERS rating), proportional to capacity. Mass: 20 kg of CVT, clutch
and containment plus 0.04 kg/kJ of rotor (assumption anchored on Flybrid's published system masses).
Cost: equation 3-47, ``$4.40/kJ * E_max + $1833``.
"""

from __future__ import annotations

import sys

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from topsize.components.base import (ComponentSpec, Production, Prepared, Size, compiled, inlined, pack, record_dtype,
                                     signals)
from topsize.components.scale import SizeBounds


class FlywheelParams(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    bounds_kj: SizeBounds = SizeBounds(lower=100.0, upper=600.0)
    max_speed_rpm: float = Field(default=64000.0, gt=0)
    min_speed_share: float = Field(default=0.5, ge=0, lt=1)
    cvt_efficiency: float = Field(default=0.85, gt=0, le=1)
    bearing_loss_nm_per_400kj: float = Field(default=0.03, ge=0)
    power_kw_per_kj: float = Field(default=60.0 / 400.0, gt=0)
    fixed_mass_kg: float = Field(default=20.0, ge=0)
    mass_kg_per_kj: float = Field(default=0.04, ge=0)
    cost_usd_per_kj: float = 4.40
    cost_usd_fixed: float = 1833.0

    @property
    def max_speed_rad_s(self) -> float:
        return self.max_speed_rpm * 2 * np.pi / 60

    def inertia_kg_m2(self, energy_kj) -> np.ndarray:
        return 2.0 * np.asarray(energy_kj, dtype=float) * 1e3 / self.max_speed_rad_s**2

    def min_energy_j(self, energy_kj) -> np.ndarray:
        return np.asarray(energy_kj, dtype=float) * 1e3 * self.min_speed_share**2

    def max_power_w(self, energy_kj) -> np.ndarray:
        return self.power_kw_per_kj * np.asarray(energy_kj, dtype=float) * 1e3

    def loss_torque_nm(self, energy_kj) -> np.ndarray:
        """Bearing drag at full speed (N m)."""
        return self.bearing_loss_nm_per_400kj * np.asarray(energy_kj, dtype=float) / 400.0

    def mass_kg(self, energy_kj) -> np.ndarray:
        return self.fixed_mass_kg + self.mass_kg_per_kj * np.asarray(energy_kj, dtype=float)

    def cost_usd(self, energy_kj) -> np.ndarray:
        return self.cost_usd_per_kj * np.asarray(energy_kj, dtype=float) + self.cost_usd_fixed

    def records(self, energy_kj) -> np.ndarray:
        energy_kj = np.asarray(energy_kj, dtype=float)
        valid = energy_kj > 0
        safe = np.where(valid, energy_kj, 1.0)
        return pack(RECORD, energy_kj.size, e_max_j=np.where(valid, energy_kj * 1e3, 0.0),
                    e_min_j=self.min_energy_j(safe), p_max_w=self.max_power_w(safe), loss_torque_nm=self.loss_torque_nm(safe),
                    inertia_kg_m2=np.where(valid, self.inertia_kg_m2(safe), 0.0), cvt_efficiency=self.cvt_efficiency,
                    w_max_rad_s=self.max_speed_rad_s)


RECORD = record_dtype("e_max_j", "e_min_j", "p_max_w", "loss_torque_nm", "inertia_kg_m2", "cvt_efficiency", "w_max_rad_s")
State = signals("FlywheelState", "energy_j loss_j")
Flow = signals("FlywheelFlow", "wheel_w out_w loss_w")


@inlined
def initial(r):
    return State(r.e_min_j, 0.0)


@inlined
def lowest(r):
    """The rotor at its lowest usable energy (its CVT's lowest speed), where it can give nothing more."""
    return State(r.e_min_j, 0.0)


@inlined
def valid(r):
    return r.e_max_j > 0.0 and r.inertia_kg_m2 > 0.0


@inlined
def observe(r, s):
    """Share of the usable energy stored."""
    return (s.energy_j - r.e_min_j) / (r.e_max_j - r.e_min_j)


@inlined
def run(r, s, p_request_w):
    """Deliver ``p_request_w`` at the wheels through the CVT (negative: absorb), within what the rotor
    holds and can take, with its bearing drag (equations 3-34, 3-35): (state, flow)."""
    e = s.energy_j
    spin = _spin_loss_j(r, e)
    eta = r.cvt_efficiency
    if p_request_w > 0.0:
        p = min(p_request_w, max((e - r.e_min_j - spin) * eta, 0.0))
        drawn = p / eta
    else:
        p = max(p_request_w, -max((r.e_max_j - e + spin) / eta, 0.0))
        drawn = p * eta
    e_new = max(e - spin - drawn, 0.0)
    loss = spin + abs(drawn - p)
    return State(e_new, s.loss_j + loss), Flow(p, e - e_new, loss)


@inlined
def nominal(r, s):
    """The state an energy-management controller evaluates commands in: half its usable energy."""
    return State(0.5 * (r.e_min_j + r.e_max_j), s.loss_j)


@inlined
def level_bounds(r):
    return 0.0, 1.0


@inlined
def transit(r, level, p_request_w):
    """Usable share after one step delivering ``p_request_w`` at the wheels: (share, deliverable, energy
    released)."""
    e, spin = _level_terms(r, level)
    return _transit_from(r, e, spin, p_request_w)


@inlined
def _level_terms(r, level):
    """What :func:`transit` computes from the level alone: (stored energy, drag over the step)."""
    e = r.e_min_j + level * (r.e_max_j - r.e_min_j)
    return e, _spin_loss_j(r, e)


@inlined
def _spin_loss_j(r, e):
    """The bearing drag's energy over one step with ``e`` stored."""
    w_f = np.sqrt(2.0 * max(e, 0.0) / r.inertia_kg_m2)
    return r.loss_torque_nm * (0.5 + 0.5 * w_f / r.w_max_rad_s) * w_f


@inlined
def _transit_from(r, e, spin, p_request_w):
    """:func:`transit` from a stored energy ``e`` whose drag ``spin`` is known, without branches on the level (so
    that a loop of it over a grid's levels vectorises)."""
    drawn = p_request_w / r.cvt_efficiency if p_request_w > 0.0 else p_request_w * r.cvt_efficiency
    e_new = min(e - spin - drawn, r.e_max_j)     # a full rotor takes no more (the brakes take the rest)
    # idle, it may coast below its lowest CVT speed; it cannot deliver from there
    ok = (abs(p_request_w) <= r.p_max_w * (1.0 + 1e-12)) & ((p_request_w <= 0.0) | (e_new >= r.e_min_j))
    return max((e_new - r.e_min_j) / (r.e_max_j - r.e_min_j), 0.0), ok, e - e_new


@inlined
def transit_grid(r, lo, step, n_levels):
    """What :func:`transit` computes from the level alone, at every level ``lo + j step`` of an energy
    management's grid: (stored energy, drag)."""
    e, spin = np.empty(n_levels), np.empty(n_levels)
    for j in range(n_levels):
        e[j], spin[j] = _level_terms(r, lo + j * step)
    return e, spin


@compiled
def transit_levels(r, grid, p_request_w, after):
    """Into ``after``: :func:`transit`'s share from every level of ``grid`` at ``p_request_w``, NaN where it is
    infeasible (the same bits as :func:`transit`, one vectorised loop)."""
    e, spin = grid
    for j in range(e.shape[0]):
        x, ok, released = _transit_from(r, e[j], spin[j], p_request_w)
        after[j] = x if ok else np.nan


@compiled
def transit_powers(r, level, powers, after, released):
    """Into ``after`` and ``released``: :func:`transit` from ``level`` at each of ``powers`` (its share, NaN where
    infeasible, and the energy released; the same bits as :func:`transit`, one loop)."""
    e, spin = _level_terms(r, level)
    for k in range(powers.shape[0]):
        x, ok, released[k] = _transit_from(r, e, spin, powers[k])
        after[k] = x if ok else np.nan


def prepare(size_kj: np.ndarray, ctx) -> Prepared:
    f = ctx.components.flywheel
    safe = np.where(size_kj > 0, size_kj, 1.0)
    return Prepared(f.records(size_kj), f.mass_kg(safe), f.cost_usd(safe), size_kj)


def _metrics(prepared, final, trip):
    return {"flywheel_final_kj": final[:, State._fields.index("energy_j")] / 1e3}


SPEC = ComponentSpec(
    name="flywheel", module=sys.modules[__name__], role="storage", protocol="mechanical_store",
    input_domain="mechanical", output_domain="mechanical", params_field="flywheel", params=FlywheelParams,
    size=Size("flywheel_kj", "kJ", "bounds_kj", "flywheel"), record=RECORD, state=State, flow=Flow, prepare=prepare,
    label="flywheel with CVT", trace_prefix="flywheel", mass_part="flywheel", mass_label="flywheel", colour="#756bb1",
    metrics=_metrics, metric_units={"flywheel_final_kj": "kJ"}, trace_state=("energy_j",),
    fills=("kinetic store",),
    production=Production("flywheel_kg_co2e_per_kg"),
)
