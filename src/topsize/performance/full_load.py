"""From sized designs to their performance figures, batched over designs.

    evaluator = PerformanceEvaluator(vehicle, components, settings)
    table = evaluator.table(batch)            # one row per design of a TopologyBatch
    curves = evaluator.curves(batch)          # full-load force and acceleration over speed

The vehicle side is computed once per evaluator: the speed grid, the flat-road resistance on it split as
``F = fixed + m per_kg`` (:meth:`topsize.vehicle.Vehicle.road_load_terms`), and the driven axle's grip. With
rolling-resistance coefficient ``f``, friction ``mu``, static driven-axle share ``s``, centre-of-gravity
height ``h`` and wheelbase ``L``, the normal load on the driven axle while it pulls ``F_x`` is
``m g cos(theta) s +- (F_x - F_rr) h / L`` (plus for the rear axle, minus for the front: the load moves
rearwards), so the greatest tractive force ``F_x <= mu N`` is ``k_slip m g cos(theta)`` with (Wong, *Theory
of Ground Vehicles*, section 3.1)::

    rear-driven   k_slip = mu (s - f h / L) / (1 - mu h / L)
    front-driven  k_slip = mu (s + f h / L) / (1 + mu h / L)
    all wheels    k_slip = mu

never more than ``mu`` (all the weight on the driven axle). The mass of every manoeuvre is the design's
(glider, powertrain, payload) plus ``settings.driver_kg``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from topsize.components.base import pack
from topsize.components.registry import COMPONENTS
from topsize.kernels.headroom import call_with_headroom
from topsize.kernels.performance import kernel_for
from topsize.performance.settings import PerformanceSettings
from topsize.performance.signals import PARAMS
from topsize.simulate.junctions import arrangement_of
from topsize.vehicle import GRAVITY_MPS2

KMH = 1.0 / 3.6
ACCELERATIONS_KMH = ((0.0, 100.0), (80.0, 120.0))
START_COLUMN = "max_start_grade_pct"
TOP_SPEED_COLUMN = "top_speed_kmh"
CURVE_FIELDS = ("force_n", "force_before_slip_n", "accel_mps2", "option")


def accel_column(from_kmh: float, to_kmh: float) -> str:
    return f"accel_{from_kmh:g}_{to_kmh:g}_s"


def grade_column(at_kmh: float) -> str:
    return f"max_grade_pct_at_{at_kmh:g}kmh"


PERFORMANCE_UNITS = {TOP_SPEED_COLUMN: "km/h", START_COLUMN: "%", **{accel_column(a, b): "s" for a, b in ACCELERATIONS_KMH}}


@dataclass(frozen=True)
class Manoeuvres:
    """Which figures to compute: acceleration intervals and the speeds of the grade figures (km/h)."""

    accelerations_kmh: tuple[tuple[float, float], ...] = ACCELERATIONS_KMH
    grade_speeds_kmh: tuple[float, ...] = (80.0,)

    def columns(self) -> list[str]:
        return ([TOP_SPEED_COLUMN] + [accel_column(a, b) for a, b in self.accelerations_kmh]
                + [grade_column(v) for v in self.grade_speeds_kmh] + [START_COLUMN])


def rolling_coefficient(vehicle, mass_kg: np.ndarray) -> np.ndarray:
    """Rolling-resistance coefficient ``f`` (coast-down form: ``A`` over the weight)."""
    mass_kg = np.asarray(mass_kg, dtype=float)
    if vehicle.road_load is None:
        return np.full(mass_kg.shape, vehicle.rolling_resistance)
    rl = vehicle.road_load
    return rl.a_n / (GRAVITY_MPS2 * (rl.reference_mass_kg if rl.reference_mass_kg else mass_kg)) * np.ones(mass_kg.shape)


def slip_coefficient(vehicle, mass_kg: np.ndarray) -> np.ndarray:
    """``k_slip``: the driven axle's greatest tractive force over the weight ``m g cos(theta)``."""
    mu = vehicle.tyre_road_friction
    if vehicle.driven_axle == "all":
        return np.full(np.shape(mass_kg), mu)
    f = rolling_coefficient(vehicle, mass_kg)
    lever = vehicle.cg_height_m / vehicle.wheelbase_m
    s = vehicle.driven_axle_load_share
    if vehicle.driven_axle == "rear":
        k = np.where(mu * lever < 1.0, mu * (s - f * lever) / np.maximum(1.0 - mu * lever, 1e-12), mu)
    else:
        k = mu * (s + f * lever) / (1.0 + mu * lever)
    return np.clip(k, 0.0, mu)


class PerformanceEvaluator:
    """Full-load performance of designs of any topology on one vehicle."""

    def __init__(self, vehicle, components, settings: PerformanceSettings | None = None,
                 manoeuvres: Manoeuvres | None = None):
        self.vehicle = vehicle
        self.components = components
        self.settings = settings or PerformanceSettings()
        self.manoeuvres = manoeuvres or Manoeuvres(grade_speeds_kmh=(self.settings.grade_speed_kmh,))
        s = self.settings
        self.speed = np.arange(0.0, s.max_speed_kmh * KMH + s.speed_step_mps, s.speed_step_mps)
        self.road_fixed, self.road_per_kg = vehicle.road_load_terms(self.speed, np.zeros_like(self.speed),
                                                                    np.zeros_like(self.speed))
        m = self.manoeuvres
        self.accel_from = np.array([a for a, _ in m.accelerations_kmh], dtype=float) * KMH
        self.accel_to = np.array([b for _, b in m.accelerations_kmh], dtype=float) * KMH
        # the grade figures, then the standing start (rolling resistance as the wheels begin to turn)
        self.grade_v = np.array([*m.grade_speeds_kmh, 0.0], dtype=float) * KMH
        rolling_v = np.maximum(self.grade_v, 1e-3)
        self.grade_fixed, self.grade_rolling = vehicle.road_load_terms(rolling_v, np.zeros_like(rolling_v),
                                                                       np.zeros_like(rolling_v))
        self.grade_fixed = np.where(self.grade_v > 0, self.grade_fixed, 0.0)

    def params(self, topology) -> np.ndarray:
        s, v = self.settings, self.vehicle
        geared = any(COMPONENTS[c].protocol == "gearbox" for c in topology.slots().values() if c)
        shift = 0.0
        if geared:
            shift = s.shift_time_manual_s if v.gearbox().manual else s.shift_time_automatic_s
        return pack(PARAMS, 1, radius_m=v.wheel_radius_m, aux_w=v.aux_power_w, rot_factor=v.rotating_mass_factor,
                    lowest=1.0 if s.charge == "lowest" else 0.0, engine_j_per_m3=s.engine_inertia_kg_m2_per_l * 1e3,
                    machine_j_per_nm=s.machine_inertia_kg_m2_per_nm, shift_s=shift, dv=s.speed_step_mps,
                    g=GRAVITY_MPS2)

    def mass_kg(self, batch) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(batch.mass_kg["mass_kg"], dtype=float) + self.settings.driver_kg)

    def _records(self, batch) -> list[np.ndarray]:
        arrangement = arrangement_of(batch.topology)
        return [np.ascontiguousarray(batch.placed[placeholder].record) for _, placeholder, _ in arrangement.roles]

    def raw(self, batch) -> np.ndarray:
        """(n, 1 + accelerations + grades + 1): top speed (m/s), times (s), grades (rise over run)."""
        kernel = kernel_for(batch.topology)
        mass = self.mass_kg(batch)
        out = np.zeros((batch.n, 1 + self.accel_from.size + self.grade_v.size))
        call_with_headroom(kernel.figures_batch, self.speed, self.road_fixed, self.road_per_kg, mass,
                           slip_coefficient(self.vehicle, mass), self.params(batch.topology), self.accel_from,
                           self.accel_to, self.grade_v, self.grade_fixed, self.grade_rolling, *self._records(batch),
                           out)
        return out

    def table(self, batch) -> pd.DataFrame:
        """One row per design: ``top_speed_kmh``, ``accel_<from>_<to>_s`` (inf: never reached),
        ``max_grade_pct_at_<v>kmh`` and ``max_start_grade_pct``. A vehicle whose maker limits its top speed
        (``max_speed_kmh``) reaches at most that speed, and never a higher one of a manoeuvre."""
        out = self.raw(batch)
        p = self.accel_from.size
        limit = self.vehicle.max_speed_kmh
        top = out[:, 0] / KMH
        columns = {TOP_SPEED_COLUMN: top if limit is None else np.minimum(top, limit)}
        for q, (a, b) in enumerate(self.manoeuvres.accelerations_kmh):
            columns[accel_column(a, b)] = out[:, 1 + q] if limit is None or b <= limit else np.full(batch.n, np.inf)
        for q, v in enumerate(self.manoeuvres.grade_speeds_kmh):
            columns[grade_column(v)] = 100.0 * out[:, 1 + p + q]
        columns[START_COLUMN] = 100.0 * out[:, -1]
        return pd.DataFrame(columns)

    def curves(self, batch) -> dict[str, np.ndarray]:
        """Full-load curves over ``speed_mps``: force within and before the slip limit (N), acceleration
        (m/s^2) and the option (gear index, 0-based) giving it, each (n, speeds)."""
        kernel = kernel_for(batch.topology)
        mass = self.mass_kg(batch)
        out = np.zeros((batch.n, self.speed.size, len(CURVE_FIELDS)))
        call_with_headroom(kernel.curves_batch, self.speed, self.road_fixed, self.road_per_kg, mass,
                           slip_coefficient(self.vehicle, mass), self.params(batch.topology), *self._records(batch),
                           out)
        curves = {name: out[:, :, j] for j, name in enumerate(CURVE_FIELDS)}
        curves["speed_mps"] = self.speed
        curves["road_n"] = self.road_fixed[None, :] + mass[:, None] * self.road_per_kg[None, :]
        return curves
