"""Lithium-ion battery pack: the Rint model of section 3.2.1, scaled by parallel strings.

Cells: Panasonic NCR18650, 2.9 Ah and 45 g (datasheet, thesis 3.2.1.1); 94 in series per string
(Smart ED pack voltage / cell voltage), so each string holds about 1 kWh and the number of strings
``n_p = round(E / E_string)`` sets the capacity. Per pack (equations 3-19..3-28)::

    U_ocv = n_s U_ocv,cell(SOC)          R_b = R_0 n_s / n_p          Q_b = Q_cell n_p
    U_L = U_ocv - I R_b        P_t = U_L I     =>  I = (U_ocv - sqrt(U_ocv^2 - 4 R_b P_t)) / (2 R_b)
    SOC(t) = SOC_init - integral(I dt) / (3600 Q_b)                                   (3-20)

``R_0`` is chosen so that the 16.5 kWh Smart ED pack (17 strings) has the 0.43 ohm the thesis fitted
(3.2.1.2): R_0 = 0.43 * 17 / 94 = 0.0778 ohm per cell, interconnects and contactors lumped in.

The thesis's OCV map (Figure 27) has no published data; we use a typical NCA 18650 open-circuit
voltage curve (3.0 V empty, 3.6-3.7 V mid, 4.18 V full), which sets the 94-cell string at about
348 V mid-SOC, close to the Smart ED bus voltage. Current limits: 3 C discharge (traction packs of
this era: Table A2's Leaf delivers 90 kW from 24 kWh, 3.75 C; the Smart ED's 30 kW is its machine's
limit), 1 C charge. The SOC window runs from ``soc_initial`` (0.9, the thesis's
start) down to ``soc_min``.

Ageing (the ``battery_soh`` component, section 7.3): the state of health falls with charge throughput,
faster at high current and at every change of current direction, the two mechanisms the FUTURE
Vehicle project tracked::

    dSOH = -k_cycle |I| dt / (2 Q) (1 + (C / C_ref)^2) - k_rev [sign of I changed]

with ``k_cycle`` = 1e-4 per equivalent full cycle (80 % left after about 2000 cycles at low rate),
``C_ref`` = 2 C and ``k_rev`` = 2e-7 per reversal (assumptions of a semi-empirical model; the thesis
gives no figures). The end of life is at 80 % SOH, which prices the capacity lost per km.

Pack mass: cell mass over ``cell_mass_fraction`` (0.35: modules, housing, cooling and BMS weigh
about twice the cells, giving 81 Wh/kg at pack level, the Nissan Leaf's 2011 pack of 24 kWh and
294 kg, typical of the packs of the thesis's time). Cost: equation 3-44,
``$22/kW * P_max + $700/kWh * E + $680`` with ``P_max`` the 3 C discharge power at nominal voltage.
``chemistry`` (``nca`` for the thesis's NCR18650, ``nmc``, ``lfp``) names the cathode; the life-cycle
model (:mod:`topsize.lifecycle`) reads it for the pack's production CO2.

Balance of plant (zero in ``thesis-2014`` and ``2022``, whose masses are the thesis's): what a car with a
plug-in pack carries besides the pack, counted in the battery's mass::

    m_balance = charger_kw * charger_kg_per_kw + electric_system_mass_kg + structure_mass_kg

the on-board AC charger by its rating; the high-voltage harness and junction box, the 12 V DC/DC
converter, the electric cabin heater and the battery's thermal loop outside the pack; and the pack's
mounting and crash structure with the chassis reinforcement the heavier car needs (values and
sources: the technology files, e.g. ``2025``). Its price (zero in ``thesis-2014`` and ``2022``) is added
to the pack's in ``cost_usd`` (and so in the cost of ownership's purchase)::

    c_balance = charger_kw * charger_cost_usd_per_kw + electric_system_cost_usd + structure_cost_usd

A replacement pack (:mod:`topsize.lifecycle.tco`) is priced per kWh alone: the balance of plant stays.
"""

from __future__ import annotations

import sys
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from topsize.components.base import (ComponentSpec, Production, Prepared, Size, compiled, inlined, pack, record_dtype,
                                     signals)
from topsize.components.part_catalogue import module_counts
from topsize.components.scale import SizeBounds

OCV_SOC = np.linspace(0.0, 1.0, 21)
OCV_CELL_V = np.array([
    3.00, 3.30, 3.43, 3.50, 3.55, 3.58, 3.61, 3.64, 3.67, 3.70, 3.74,
    3.78, 3.82, 3.86, 3.90, 3.95, 4.00, 4.05, 4.10, 4.14, 4.18,
])


class BatteryParams(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    chemistry: Literal["nca", "nmc", "lfp"] = "nca"
    bounds_kwh: SizeBounds = SizeBounds(lower=8.0, upper=80.0)
    cell_capacity_ah: float = Field(default=2.9, gt=0)
    cell_mass_kg: float = Field(default=0.045, gt=0)
    cell_nominal_v: float = Field(default=3.6, gt=0)
    cells_in_series: int = Field(default=94, ge=1)
    cell_resistance_ohm: float = Field(default=0.43 * 17 / 94, gt=0)
    cell_mass_fraction: float = Field(default=0.35, gt=0, le=1)
    max_discharge_c: float = Field(default=3.0, gt=0)
    max_charge_c: float = Field(default=1.0, gt=0)
    soc_initial: float = Field(default=0.9, gt=0, le=1)
    soc_min: float = Field(default=0.1, ge=0, lt=1)
    soh_loss_per_full_cycle: float = Field(default=1e-4, ge=0)
    soh_c_rate_ref: float = Field(default=2.0, gt=0)
    soh_loss_per_reversal: float = Field(default=2e-7, ge=0)
    soh_end_of_life: float = Field(default=0.8, gt=0, lt=1)
    cost_usd_per_kw: float = 22.0
    cost_usd_per_kwh: float = 700.0
    cost_usd_fixed: float = 680.0
    charger_kw: float = Field(default=0.0, ge=0, le=50, description="on-board AC charger rating (kW)")
    charger_kg_per_kw: float = Field(default=0.0, ge=0, le=5, description="on-board charger mass per kW of rating")
    electric_system_mass_kg: float = Field(default=0.0, ge=0, le=300, description="HV harness and junction box, "
                                           "12 V DC/DC, cabin heater, battery thermal loop outside the pack (kg)")
    structure_mass_kg: float = Field(default=0.0, ge=0, le=300, description="pack mounting, crash structure and "
                                     "chassis reinforcement (kg)")
    charger_cost_usd_per_kw: float = Field(default=0.0, ge=0, le=500, description="on-board charger price per kW "
                                           "of rating (USD/kW)")
    electric_system_cost_usd: float = Field(default=0.0, ge=0, le=20_000, description="price of the electric system "
                                            "outside the pack (USD)")
    structure_cost_usd: float = Field(default=0.0, ge=0, le=20_000, description="price of the pack's mounting and "
                                      "crash structure (USD)")

    @model_validator(mode="after")
    def _window(self) -> "BatteryParams":
        if self.soc_min >= self.soc_initial:
            raise ValueError(f"soc_min ({self.soc_min}) must be below soc_initial ({self.soc_initial})")
        return self

    @property
    def string_kwh(self) -> float:
        return self.cells_in_series * self.cell_nominal_v * self.cell_capacity_ah / 1e3

    def strings(self, capacity_kwh) -> np.ndarray:
        """Parallel strings for a requested capacity (at least one)."""
        return np.maximum(np.rint(np.asarray(capacity_kwh, dtype=float) / self.string_kwh), 1.0)

    def capacity_kwh(self, strings) -> np.ndarray:
        return np.asarray(strings, dtype=float) * self.string_kwh

    def resistance_ohm(self, strings) -> np.ndarray:
        return self.cell_resistance_ohm * self.cells_in_series / np.asarray(strings, dtype=float)

    def capacity_as(self, strings) -> np.ndarray:
        return 3600.0 * self.cell_capacity_ah * np.asarray(strings, dtype=float)

    def max_power_w(self, strings) -> np.ndarray:
        return self.max_discharge_c * self.cell_capacity_ah * np.asarray(strings, dtype=float) * self.cells_in_series * self.cell_nominal_v

    def mass_kg(self, strings) -> np.ndarray:
        return np.asarray(strings, dtype=float) * self.cells_in_series * self.cell_mass_kg / self.cell_mass_fraction

    def electronics_mass_kg(self) -> float:
        """Charger and electric system outside the pack (kg): power electronics, copper, heater."""
        return self.charger_kw * self.charger_kg_per_kw + self.electric_system_mass_kg

    def balance_mass_kg(self) -> float:
        """Everything besides the pack that the battery's mass carries (kg; see the module docstring)."""
        return self.electronics_mass_kg() + self.structure_mass_kg

    def balance_cost_usd(self) -> float:
        """Price of the balance of plant besides the pack (USD; see the module docstring)."""
        return self.charger_kw * self.charger_cost_usd_per_kw + self.electric_system_cost_usd + self.structure_cost_usd

    def cost_usd(self, strings) -> np.ndarray:
        return (self.cost_usd_per_kw * self.max_power_w(strings) / 1e3
                + self.cost_usd_per_kwh * self.capacity_kwh(strings) + self.cost_usd_fixed)

    def records(self, strings, ageing: bool) -> np.ndarray:
        """Compiled parameter records of packs of ``strings`` parallel strings."""
        strings = np.asarray(strings, dtype=float)
        return pack(RECORD, strings.size, r_ohm=self.resistance_ohm(strings), q_as=self.capacity_as(strings),
                    i_dis_a=self.max_discharge_c * self.cell_capacity_ah * strings,
                    i_chg_a=self.max_charge_c * self.cell_capacity_ah * strings, soc_initial=self.soc_initial,
                    soc_min=self.soc_min, ageing=1.0 if ageing else 0.0, k_cycle=self.soh_loss_per_full_cycle,
                    c_ref=self.soh_c_rate_ref, k_rev=self.soh_loss_per_reversal, ocv_v=self.ocv_table())

    def module_records(self, module, modules, ageing: bool) -> np.ndarray:
        """Records of packs of ``modules`` catalogue modules in series: ``R = n R_module``, the module's
        charge, current limits and OCV times ``n``. What the module leaves out is this model's cell
        scaled to the module: its resistance at the same ohm-amp-hours per volt, its C-rates, its OCV
        curve stretched to the module's nominal voltage."""
        n = np.asarray(modules, dtype=float)
        r_module = module.resistance_ohm or (self.cell_resistance_ohm * self.cell_capacity_ah / module.capacity_ah
                                             * module.nominal_v / self.cell_nominal_v)
        ocv = np.asarray(module.ocv_v) if module.ocv_v else OCV_CELL_V * module.nominal_v / self.cell_nominal_v
        return pack(RECORD, n.size, r_ohm=n * r_module, q_as=3600.0 * module.capacity_ah,
                    i_dis_a=(module.max_discharge_c or self.max_discharge_c) * module.capacity_ah,
                    i_chg_a=(module.max_charge_c or self.max_charge_c) * module.capacity_ah,
                    soc_initial=self.soc_initial, soc_min=self.soc_min, ageing=1.0 if ageing else 0.0,
                    k_cycle=self.soh_loss_per_full_cycle, c_ref=self.soh_c_rate_ref, k_rev=self.soh_loss_per_reversal,
                    ocv_v=n[:, None] * ocv[None, :])

    def module_mass_kg(self, module, modules) -> np.ndarray:
        """The module's mass (its share of the pack, housing included, as its source gives it), else this
        model's pack mass per kWh."""
        per_module = module.mass_kg or (self.mass_kg(1.0) / self.string_kwh * module.energy_kwh)
        return np.asarray(modules, dtype=float) * per_module

    def module_cost_usd(self, module, modules) -> np.ndarray:
        """The module's price times the count, else equation 3-44 for the pack's energy and power."""
        n = np.asarray(modules, dtype=float)
        if module.cost_usd is not None:
            return n * module.cost_usd
        power_kw = (module.max_discharge_c or self.max_discharge_c) * module.energy_kwh * n
        return self.cost_usd_per_kw * power_kw + self.cost_usd_per_kwh * module.energy_kwh * n + self.cost_usd_fixed

    def ocv_table(self) -> np.ndarray:
        """Pack open-circuit voltage at SOC 0, 0.05, ..., 1 (V)."""
        return OCV_CELL_V * self.cells_in_series


RECORD = record_dtype("r_ohm", "q_as", "i_dis_a", "i_chg_a", "soc_initial", "soc_min", "ageing", "k_cycle", "c_ref",
                      "k_rev", tables=(("ocv_v", OCV_SOC.size),))
State = signals("BatteryState", "soc min_soc chem_j peak_c sq_current_a2s soh i_prev_a loss_j")
Flow = signals("BatteryFlow", "current_a ocv_v terminal_w out_w loss_w")
F_POWER, F_SOC = 1, 2


@inlined
def open_circuit_voltage(soc, table):
    """Linear interpolation of the pack OCV on the uniform SOC grid of ``table``."""
    n = table.shape[0] - 1
    x = soc * n
    if x <= 0.0:
        return table[0]
    if x >= n:
        return table[n]
    i = int(x)
    f = x - i
    return table[i] + f * (table[i + 1] - table[i])


@inlined
def current_for_power(p_terminal_w, u_ocv, r_ohm):
    """Rint current for a terminal power (positive discharging); NaN when beyond the maximum power (the square
    root of a negative discriminant is NaN under NumPy's error model: no branch, so that a loop of it vectorises)."""
    return (u_ocv - np.sqrt(u_ocv * u_ocv - 4.0 * r_ohm * p_terminal_w)) / (2.0 * r_ohm)


@inlined
def terminal_power_w(current_a, u_ocv, r_ohm):
    return (u_ocv - current_a * r_ohm) * current_a


@inlined
def soh_loss(r, current_a, previous_current_a):
    """State of health lost in one 1 s step (see the module docstring)."""
    c_rate = abs(current_a) * 3600.0 / r.q_as
    loss = r.k_cycle * abs(current_a) / (2.0 * r.q_as) * (1.0 + (c_rate / r.c_ref) ** 2)
    if current_a * previous_current_a < 0.0 and abs(current_a) > 0.5 and abs(previous_current_a) > 0.5:
        loss += r.k_rev
    return loss


@inlined
def initial(r):
    return State(r.soc_initial, r.soc_initial, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)


@inlined
def lowest(r):
    """The pack at its lowest operating charge (``soc_min``), where its power is least."""
    return State(r.soc_min, r.soc_min, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)


@inlined
def valid(r):
    return r.r_ohm > 0.0 and r.q_as > 0.0


@inlined
def observe(r, s):
    """The state of energy a controller watches: the SOC."""
    return s.soc


@inlined
def limits(r, s):
    """Terminal power at the charge and discharge current limits (W, charging negative); a full
    battery takes no charge."""
    u = open_circuit_voltage(s.soc, r.ocv_v)
    i_chg = charge_current_limit_a(r, s.soc)
    return terminal_power_w(-i_chg, u, r.r_ohm), terminal_power_w(r.i_dis_a, u, r.r_ohm)


@inlined
def charge_current_limit_a(r, soc):
    """The charge current the pack takes at ``soc`` (A): its limit, and no more than fills it within the step."""
    return min(r.i_chg_a, max((1.0 - soc) * r.q_as, 0.0))


@inlined
def current_limits(r, s):
    """(-charge current limit, discharge current limit) in A."""
    return -charge_current_limit_a(r, s.soc), r.i_dis_a


@inlined
def current_for_terminal_power(r, s, p_terminal_w):
    return current_for_power(p_terminal_w, open_circuit_voltage(s.soc, r.ocv_v), r.r_ohm)


@inlined
def run(r, s, p_terminal_w):
    """One step at terminal power ``p_terminal_w`` (equations 3-19, 3-20): (state, flow, failure code).

    A current beyond the discharge limit or a power beyond what the cell can give fails with
    ``F_POWER`` and leaves the state as it was; an SOC below the window fails with ``F_SOC``."""
    u = open_circuit_voltage(s.soc, r.ocv_v)
    i = current_for_power(p_terminal_w, u, r.r_ohm)
    if not np.isfinite(i) or i > r.i_dis_a * (1.0 + 1e-12):
        return s, Flow(0.0, u, 0.0, 0.0, 0.0), F_POWER
    soc = s.soc - i / r.q_as
    loss = i * i * r.r_ohm
    soh, i_prev = s.soh, s.i_prev_a
    if r.ageing > 0.0:
        soh -= soh_loss(r, i, i_prev)
        i_prev = i if abs(i) > 0.5 else i_prev
    c_rate = abs(i) * 3600.0 / r.q_as
    state = State(soc, min(s.min_soc, soc), s.chem_j + u * i, max(s.peak_c, c_rate), s.sq_current_a2s + i * i,
                  soh, i_prev, s.loss_j + loss)
    return state, Flow(i, u, p_terminal_w, u * i, loss), F_SOC if soc < r.soc_min else 0


@inlined
def nominal(r, s):
    """The state an energy-management controller evaluates commands in: its start."""
    return s


@inlined
def level_bounds(r):
    """The SOC window an energy-management controller may use."""
    return r.soc_min, 1.0


@inlined
def transit(r, level, p_terminal_w):
    """SOC after one step at terminal power from SOC ``level``: (SOC, within the limits, chemical power).

    A charge beyond the charge limit is held at it (the junction brakes the rest by friction, or the source
    gives less); a discharge beyond the discharge limit, or below the SOC window, is infeasible."""
    u, i_chg = _level_terms(r, level)
    return _transit_from(level, u, i_chg, p_terminal_w, r.r_ohm, r.q_as, r.i_dis_a, r.soc_min)


@inlined
def _level_terms(r, level):
    """What :func:`transit` computes from the level alone: (OCV, charge-current limit)."""
    return open_circuit_voltage(level, r.ocv_v), charge_current_limit_a(r, level)


@inlined
def _transit_from(level, u, i_chg, p_terminal_w, r_ohm, q_as, i_dis_a, soc_min):
    """:func:`transit` from a level whose OCV ``u`` and charge-current limit ``i_chg`` are known, written without
    branches (selects; ``i - i == 0`` is ``isfinite(i)``) so that a loop of it over a grid's levels vectorises."""
    i = current_for_power(p_terminal_w, u, r_ohm)
    i = -i_chg if i < -i_chg else i
    after = level - i / q_as
    ok = (i - i == 0.0) & (i <= i_dis_a * (1.0 + 1e-12)) & (soc_min <= after)
    return after, ok, u * i


@inlined
def transit_grid(r, lo, step, n_levels):
    """What :func:`transit` computes from the level alone, at every level ``lo + j step`` of an energy
    management's grid: (levels, OCV, charge-current limit)."""
    levels, u, i_chg = np.empty(n_levels), np.empty(n_levels), np.empty(n_levels)
    for j in range(n_levels):
        levels[j] = lo + j * step
        u[j], i_chg[j] = _level_terms(r, levels[j])
    return levels, u, i_chg


@compiled
def transit_levels(r, grid, p_terminal_w, after):
    """Into ``after``: :func:`transit`'s charge from every level of ``grid`` at ``p_terminal_w``, NaN where it
    is infeasible (the same bits as :func:`transit`, one vectorised loop)."""
    levels, u, i_chg = grid
    r_ohm, q_as, i_dis_a, soc_min = r.r_ohm, r.q_as, r.i_dis_a, r.soc_min
    for j in range(levels.shape[0]):
        x, ok, chem = _transit_from(levels[j], u[j], i_chg[j], p_terminal_w, r_ohm, q_as, i_dis_a, soc_min)
        after[j] = x if ok else np.nan


@compiled
def transit_powers(r, level, powers, after, chem):
    """Into ``after`` and ``chem``: :func:`transit` from ``level`` at each of ``powers`` (its charge, NaN where
    infeasible, and its chemical power; the same bits as :func:`transit`, one vectorised loop)."""
    u, i_chg = _level_terms(r, level)
    r_ohm, q_as, i_dis_a, soc_min = r.r_ohm, r.q_as, r.i_dis_a, r.soc_min
    for k in range(powers.shape[0]):
        x, ok, chem[k] = _transit_from(level, u, i_chg, powers[k], r_ohm, q_as, i_dis_a, soc_min)
        after[k] = x if ok else np.nan


@inlined
def idle(r, s):
    """A step with no current."""
    return run(r, s, 0.0)


def prepare_plain(size_kwh: np.ndarray, ctx) -> Prepared:
    return _prepare(size_kwh, ctx, ageing=False, field="battery")


def prepare_ageing(size_kwh: np.ndarray, ctx) -> Prepared:
    return _prepare(size_kwh, ctx, ageing=True, field="battery")


def prepare_power(size_kwh: np.ndarray, ctx) -> Prepared:
    return _prepare(size_kwh, ctx, ageing=False, field="power_battery")


_COMPONENT_OF = {"battery": ("battery", "battery_soh"), "power_battery": ("power_battery", "power_battery")}


def _prepare(size_kwh: np.ndarray, ctx, ageing: bool, field: str) -> Prepared:
    """Packs of whole strings nearest ``size_kwh``: mass (cells over their mass fraction), cost (3-44), both
    with the balance of plant, records;
    with a catalogue, whole modules in series nearest ``size_kwh``."""
    b = getattr(ctx.components, field)
    choice = ctx.components.catalogue(_COMPONENT_OF[field][1 if ageing else 0])
    if choice is not None:
        return _prepare_modules(size_kwh, b, choice, ageing)
    valid = size_kwh > 0
    strings = b.strings(np.where(valid, size_kwh, 1.0))
    record = b.records(strings, ageing)
    record["r_ohm"] = np.where(valid, record["r_ohm"], 0.0)
    record["q_as"] = np.where(valid, record["q_as"], 0.0)
    return Prepared(record, b.mass_kg(strings) + b.balance_mass_kg(), b.cost_usd(strings) + b.balance_cost_usd(),
                    np.where(valid, b.capacity_kwh(strings), size_kwh))


def catalogue_module_size(choice, components, component: str) -> float:
    """Energy of one catalogue module (kWh): what one module adds to the size key ``battery_kwh``."""
    return choice.the_module.energy_kwh


def _prepare_modules(size_kwh: np.ndarray, b: BatteryParams, choice, ageing: bool) -> Prepared:
    module = choice.the_module
    n = module_counts(size_kwh, module.energy_kwh)
    valid = np.isfinite(n)
    count = np.where(valid, n, 1.0)
    record = b.module_records(module, count, ageing)
    record["r_ohm"] = np.where(valid, record["r_ohm"], 0.0)
    record["q_as"] = np.where(valid, record["q_as"], 0.0)
    return Prepared(record, b.module_mass_kg(module, count) + b.balance_mass_kg(),
                    b.module_cost_usd(module, count) + b.balance_cost_usd(),
                    np.where(valid, count * module.energy_kwh, size_kwh))


def _column(final, name):
    return final[:, State._fields.index(name)]


def _metrics(prepared, final, trip):
    sq = _column(final, "sq_current_a2s")
    return {"final_soc": _column(final, "soc"), "min_soc": _column(final, "min_soc"),
            "battery_peak_c_rate": _column(final, "peak_c"),
            "battery_rms_current_a": np.sqrt(sq / np.maximum(trip.steps, 1.0))}


def _ageing_metrics(prepared, final, trip):
    eol = trip.components.battery.soh_end_of_life
    soh = _column(final, "soh")
    lost = 1.0 - soh
    per_km = 1.0 / trip.distance_km if trip.distance_km > 0 else np.nan
    return {**_metrics(prepared, final, trip), "final_soh": soh,
            "capacity_lost_pct_per_1000km": lost * 100.0 * per_km * 1000.0,
            "battery_wear_usd_per_km": lost / (1.0 - eol) * prepared.cost_usd * per_km}


def deficit_j(prepared, final):
    """Chemical energy to put back to restore the initial SOC (J; negative when it ended fuller)."""
    return _column(final, "chem_j")


def production_kg_co2e(column, pack: BatteryParams, life) -> np.ndarray:
    """kg CO2e of producing the pack and its balance of plant (:mod:`topsize.lifecycle.lca`): the pack per
    kWh by chemistry and producing region, the charger and electric system at the machine's per-kg factor
    (power electronics and copper), the structure at the glider's."""
    balance = pack.electronics_mass_kg() * life.motor_kg_co2e_per_kg + pack.structure_mass_kg * life.glider_kg_co2e_per_kg
    return column("battery_kwh") * life.battery_factor(pack.chemistry) + balance


_COMMON = dict(
    module=sys.modules[__name__], role="storage", protocol="electric_store", input_domain="electrical",
    output_domain="electrical", params_field="battery", params=BatteryParams, size=Size("battery_kwh", "kWh", "bounds_kwh", "battery"),
    record=RECORD, state=State, flow=Flow, trace_prefix="battery", mass_part="battery", colour="#9ecae1",
    failures=("battery power/current limit exceeded", "battery SOC below its window"), trace_state=("soc",),
    grid_rechargeable=True, catalogue="battery_module", fills=("watched battery", "energy battery"),
    production=Production(kg_co2e=production_kg_co2e),
)
UNITS = {"final_soc": "-", "min_soc": "-", "battery_peak_c_rate": "C", "battery_rms_current_a": "A"}
SPEC = ComponentSpec(name="battery", prepare=prepare_plain, label="battery", metrics=_metrics, metric_units=UNITS,
                     **_COMMON)
SPEC_AGEING = ComponentSpec(
    name="battery_soh", prepare=prepare_ageing, label="battery with ageing", metrics=_ageing_metrics,
    metric_units={**UNITS, "final_soh": "-", "capacity_lost_pct_per_1000km": "%", "battery_wear_usd_per_km": "USD/km"},
    **{**_COMMON, "trace_state": ("soc", "soh")})

POWER_PARAMS = BatteryParams(
    bounds_kwh=SizeBounds(lower=0.5, upper=5.0), cell_capacity_ah=3.6, cell_mass_kg=0.25, cell_nominal_v=3.7,
    cells_in_series=56, cell_resistance_ohm=1.5e-3, cell_mass_fraction=0.57, max_discharge_c=40.0, max_charge_c=30.0,
    soc_initial=0.6, soc_min=0.3, cost_usd_per_kwh=1500.0,
)
"""A hybrid's power pack: high-power Li-ion cells (3.6 Ah, 3.7 V, 1.5 mOhm), 56 in series per string of
0.75 kWh, 40 C discharge and 30 C charge, 31 Wh/kg at pack level, after the Toyota Prius's 2016 Li-ion pack
(207 V, 3.6 Ah, 24.5 kg, about 27 kW); it works around 60 % SOC (start and the controllers' target) and
no lower than 30 %. Cost $1500/kWh (an assumption: power cells cost about twice energy cells per kWh)."""
SPEC_POWER = ComponentSpec(
    name="power_battery", prepare=prepare_power, label="hybrid power battery", metrics=_metrics, metric_units=UNITS,
    **{**_COMMON, "params_field": "power_battery", "params_default": POWER_PARAMS, "fills": ("watched battery",)})
