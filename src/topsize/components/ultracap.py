"""Ultracapacitor pack: cells in series, a capacitance behind an equivalent series resistance.

Cells: a 3000 F, 2.7 V, 0.29 mOhm cell of 0.51 kg (the Maxwell BCAP3000 class, a common traction
cell). ``n`` cells in series give ``C = C_cell / n``, ``R = n R_cell`` and ``V_max = 2.7 n``; the pack
works between ``V_max`` and ``V_min = V_max / 2``, so its usable energy is
``1/2 C (V_max^2 - V_min^2)``, three quarters of the energy at full voltage (about 2.3 Wh per cell).
The pack is sized by that usable energy (``ultracap_wh``); the cell count is rounded to a whole cell.
Per step, for a terminal power ``P`` (positive discharging)::

    I = (V - sqrt(V^2 - 4 R P)) / (2 R)        V <- V - I dt / C        P_loss = I^2 R

Current limit 300 A continuous (the cell's rated current). Mass: cell mass over 0.7 (modules,
balancing, housing). Cost: $40 per cell plus $200 (an assumption of 2014 prices, the thesis gives
none). The pack starts at ``soe_initial`` of its usable energy, where the supervisory controller
also tries to hold it.
"""

from __future__ import annotations

import sys

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from topsize.components.base import (ComponentSpec, Production, Prepared, Size, compiled, inlined, pack, record_dtype,
                                     signals)
from topsize.components.battery import current_for_power, terminal_power_w
from topsize.components.part_catalogue import module_counts
from topsize.components.scale import SizeBounds


class UltracapParams(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    bounds_wh: SizeBounds = SizeBounds(lower=50.0, upper=1000.0)
    cell_capacitance_f: float = Field(default=3000.0, gt=0)
    cell_voltage_v: float = Field(default=2.7, gt=0)
    cell_resistance_ohm: float = Field(default=0.29e-3, gt=0)
    cell_mass_kg: float = Field(default=0.51, gt=0)
    cell_mass_fraction: float = Field(default=0.7, gt=0, le=1)
    min_voltage_share: float = Field(default=0.5, gt=0, lt=1)
    max_current_a: float = Field(default=300.0, gt=0)
    soe_initial: float = Field(default=0.7, ge=0, le=1)
    cost_usd_per_cell: float = 40.0
    cost_usd_fixed: float = 200.0

    @property
    def usable_wh_per_cell(self) -> float:
        full = 0.5 * self.cell_capacitance_f * self.cell_voltage_v**2 / 3600.0
        return full * (1.0 - self.min_voltage_share**2)

    def cells(self, usable_wh) -> np.ndarray:
        return np.maximum(np.rint(np.asarray(usable_wh, dtype=float) / self.usable_wh_per_cell), 1.0)

    def usable_wh(self, cells) -> np.ndarray:
        return np.asarray(cells, dtype=float) * self.usable_wh_per_cell

    def capacitance_f(self, cells) -> np.ndarray:
        return self.cell_capacitance_f / np.asarray(cells, dtype=float)

    def resistance_ohm(self, cells) -> np.ndarray:
        return self.cell_resistance_ohm * np.asarray(cells, dtype=float)

    def max_voltage_v(self, cells) -> np.ndarray:
        return self.cell_voltage_v * np.asarray(cells, dtype=float)

    def initial_voltage_v(self, cells) -> np.ndarray:
        """Voltage at ``soe_initial`` of the usable energy."""
        v_max = self.max_voltage_v(cells)
        v_min = self.min_voltage_share * v_max
        return np.sqrt(v_min**2 + self.soe_initial * (v_max**2 - v_min**2))

    def mass_kg(self, cells) -> np.ndarray:
        return np.asarray(cells, dtype=float) * self.cell_mass_kg / self.cell_mass_fraction

    def cost_usd(self, cells) -> np.ndarray:
        return self.cost_usd_per_cell * np.asarray(cells, dtype=float) + self.cost_usd_fixed

    def module_usable_wh(self, module) -> float:
        """Usable energy of one catalogue module between full and ``min_voltage_share`` of its voltage."""
        return 0.5 * module.capacitance_f * module.rated_v**2 / 3600.0 * (1.0 - self.min_voltage_share**2)

    def module_records(self, module, modules) -> np.ndarray:
        """Records of packs of ``modules`` catalogue modules in series: ``C = C_module / n``,
        ``R = n R_module``, ``V_max = n V_module``; the voltage window, the start and, where the module
        gives none, the current limit are this model's."""
        n = np.asarray(modules, dtype=float)
        v_max = n * module.rated_v
        v_min = self.min_voltage_share * v_max
        return pack(RECORD, n.size, c_f=module.capacitance_f / n, r_ohm=n * module.resistance_ohm, v_max=v_max,
                    v_min=v_min, i_max_a=module.max_current_a or self.max_current_a,
                    v_initial=np.sqrt(v_min**2 + self.soe_initial * (v_max**2 - v_min**2)))

    def module_cost_usd(self, module, modules) -> np.ndarray:
        """The module's price times the count, else this model's price per cell for the cells the
        module's voltage needs, plus the fixed cost."""
        n = np.asarray(modules, dtype=float)
        if module.cost_usd is not None:
            return n * module.cost_usd
        cells = np.ceil(module.rated_v / self.cell_voltage_v - 1e-9)
        return self.cost_usd_per_cell * cells * n + self.cost_usd_fixed

    def records(self, cells) -> np.ndarray:
        cells = np.asarray(cells, dtype=float)
        v_max = self.max_voltage_v(cells)
        return pack(RECORD, cells.size, c_f=self.capacitance_f(cells), r_ohm=self.resistance_ohm(cells), v_max=v_max,
                    v_min=self.min_voltage_share * v_max, i_max_a=self.max_current_a, v_initial=self.initial_voltage_v(cells))


RECORD = record_dtype("c_f", "r_ohm", "v_max", "v_min", "i_max_a", "v_initial")
State = signals("UltracapState", "voltage_v loss_j")
Flow = signals("UltracapFlow", "current_a terminal_w out_w loss_w")
F_WINDOW = 1


@inlined
def initial(r):
    return State(r.v_initial, 0.0)


@inlined
def lowest(r):
    """The pack at its lowest operating charge: its minimum voltage, where it can give nothing more."""
    return State(r.v_min, 0.0)


@inlined
def valid(r):
    return r.c_f > 0.0 and r.r_ohm > 0.0 and r.v_max > r.v_min > 0.0


@inlined
def observe(r, s):
    """Share of the usable energy stored (state of energy)."""
    return (s.voltage_v * s.voltage_v - r.v_min**2) / (r.v_max**2 - r.v_min**2)


@inlined
def _effective_resistance(r):
    # over a 1 s step at constant current the voltage falls by I/C, so the pack gives up V I - I^2/(2C):
    # an effective series resistance R + 1/(2C) on the start voltage
    return r.r_ohm + 0.5 / r.c_f


@inlined
def limits(r, s):
    """Terminal power at the current limits and at the edges of the voltage window (W)."""
    i_lo, i_hi = current_limits(r, s)
    reff = _effective_resistance(r)
    return terminal_power_w(i_lo, s.voltage_v, reff), terminal_power_w(i_hi, s.voltage_v, reff)


@inlined
def current_limits(r, s):
    """(-charge current limit, discharge current limit) in A, the voltage window included."""
    v = s.voltage_v
    return -_charge_limit_a(r, v), min(r.i_max_a, max((v - r.v_min) * r.c_f, 0.0))


@inlined
def current_for_terminal_power(r, s, p_terminal_w):
    return current_for_power(p_terminal_w, s.voltage_v, _effective_resistance(r))


@inlined
def run(r, s, p_terminal_w):
    """One step at terminal power: the exact energy of a capacitor at constant current over 1 s."""
    v = s.voltage_v
    i = current_for_power(p_terminal_w, v, _effective_resistance(r))
    if not np.isfinite(i):
        return s, Flow(0.0, 0.0, 0.0, 0.0), F_WINDOW
    loss = i * i * r.r_ohm
    internal = v * i - 0.5 * i * i / r.c_f
    v_new = v - i / r.c_f
    fail = F_WINDOW if v_new < r.v_min * (1.0 - 1e-9) or v_new > r.v_max * (1.0 + 1e-9) else 0
    return State(v_new, s.loss_j + loss), Flow(i, p_terminal_w, internal, loss), fail


@inlined
def nominal(r, s):
    """The state an energy-management controller evaluates commands in: its start."""
    return s


@inlined
def level_bounds(r):
    return 0.0, 1.0


@inlined
def transit(r, level, p_terminal_w):
    """State of energy after one step at terminal power: (state of energy, within the limits, internal power)."""
    v, i_chg = _level_terms(r, level)
    return _transit_from(v, i_chg, p_terminal_w, _effective_resistance(r), r.c_f, r.v_min, r.v_max, r.i_max_a)


@inlined
def _level_terms(r, level):
    """What :func:`transit` computes from the level alone: the voltage at which the pack holds the share ``level``
    of its usable energy, and the charge-current limit there."""
    v = np.sqrt(r.v_min**2 + level * (r.v_max**2 - r.v_min**2))
    return v, _charge_limit_a(r, v)


@inlined
def _charge_limit_a(r, v):
    """The charge current the pack takes at voltage ``v`` (A): its limit, and no more than fills it."""
    return min(r.i_max_a, max((r.v_max - v) * r.c_f, 0.0))


@inlined
def _transit_from(v, i_chg, p_terminal_w, reff, c_f, v_min, v_max, i_max_a):
    """:func:`transit` from a voltage ``v`` whose charge-current limit ``i_chg`` is known, without branches (so that
    a loop of it over a grid's levels vectorises; ``i - i == 0`` is ``isfinite(i)``)."""
    i = current_for_power(p_terminal_w, v, reff)
    i = -i_chg if i < -i_chg else i          # a charge beyond its limit is held at it, as the junction does
    v_new = v - i / c_f
    after = (v_new * v_new - v_min**2) / (v_max**2 - v_min**2)
    ok = (i - i == 0.0) & (i <= i_max_a) & (v_new >= v_min)
    return after, ok, v * i - 0.5 * i * i / c_f


@inlined
def transit_grid(r, lo, step, n_levels):
    """What :func:`transit` computes from the level alone, at every level ``lo + j step`` of an energy
    management's grid: (voltage, charge-current limit)."""
    v, i_chg = np.empty(n_levels), np.empty(n_levels)
    for j in range(n_levels):
        v[j], i_chg[j] = _level_terms(r, lo + j * step)
    return v, i_chg


@compiled
def transit_levels(r, grid, p_terminal_w, after):
    """Into ``after``: :func:`transit`'s state of energy from every level of ``grid`` at ``p_terminal_w``, NaN
    where it is infeasible (the same bits as :func:`transit`, one vectorised loop)."""
    v, i_chg = grid
    reff, c_f, v_min, v_max, i_max_a = _effective_resistance(r), r.c_f, r.v_min, r.v_max, r.i_max_a
    for j in range(v.shape[0]):
        x, ok, internal = _transit_from(v[j], i_chg[j], p_terminal_w, reff, c_f, v_min, v_max, i_max_a)
        after[j] = x if ok else np.nan


@compiled
def transit_powers(r, level, powers, after, internal):
    """Into ``after`` and ``internal``: :func:`transit` from ``level`` at each of ``powers`` (its state of
    energy, NaN where infeasible, and its internal power; the same bits as :func:`transit`, one vectorised loop)."""
    v, i_chg = _level_terms(r, level)
    reff, c_f, v_min, v_max, i_max_a = _effective_resistance(r), r.c_f, r.v_min, r.v_max, r.i_max_a
    for k in range(powers.shape[0]):
        x, ok, internal[k] = _transit_from(v, i_chg, powers[k], reff, c_f, v_min, v_max, i_max_a)
        after[k] = x if ok else np.nan


def prepare(size_wh: np.ndarray, ctx) -> Prepared:
    """Packs of whole cells nearest ``size_wh`` of usable energy."""
    u = ctx.components.ultracap
    choice = ctx.components.catalogue("ultracap")
    if choice is not None:
        return _prepare_modules(size_wh, u, choice)
    valid = size_wh > 0
    cells = u.cells(np.where(valid, size_wh, 1.0))
    record = u.records(cells)
    record["c_f"] = np.where(valid, record["c_f"], 0.0)
    return Prepared(record, u.mass_kg(cells), u.cost_usd(cells), np.where(valid, u.usable_wh(cells), size_wh))


def catalogue_module_size(choice, components, component: str) -> float:
    """Usable energy of one catalogue module (Wh): what one module adds to the size key ``ultracap_wh``."""
    return components.ultracap.module_usable_wh(choice.the_module)


def _prepare_modules(size_wh: np.ndarray, u: UltracapParams, choice) -> Prepared:
    """Whole catalogue modules in series nearest ``size_wh`` of usable energy."""
    module = choice.the_module
    usable = u.module_usable_wh(module)
    n = module_counts(size_wh, usable)
    valid = np.isfinite(n)
    count = np.where(valid, n, 1.0)
    record = u.module_records(module, count)
    record["c_f"] = np.where(valid, record["c_f"], 0.0)
    return Prepared(record, count * module.mass_kg, u.module_cost_usd(module, count),
                    np.where(valid, count * usable, size_wh))


def deficit_j(prepared, final):
    """Energy the pack ended the trip short of its start (J, never negative)."""
    c = prepared.record["c_f"]
    v0, v1 = prepared.record["v_initial"], np.nan_to_num(final[:, State._fields.index("voltage_v")])
    return np.where(c > 0, np.maximum(0.5 * c * (v0**2 - v1**2), 0.0), 0.0)


SPEC = ComponentSpec(
    name="ultracap", module=sys.modules[__name__], role="storage", protocol="electric_store",
    input_domain="electrical", output_domain="electrical", params_field="ultracap", params=UltracapParams,
    size=Size("ultracap_wh", "Wh", "bounds_wh", "ultracapacitor"), record=RECORD, state=State, flow=Flow, prepare=prepare,
    label="ultracapacitor", trace_prefix="ultracap", mass_part="ultracap", colour="#e7ba52",
    failures=("ultracapacitor voltage window or power limit exceeded",), trace_state=("voltage_v",),
    catalogue="ultracap_module", fills=("power buffer",),
    production=Production("ultracap_kg_co2e_per_kg"),
)
