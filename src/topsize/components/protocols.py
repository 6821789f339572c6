"""The component protocols of the MPS, each written once as a table, and the controller roles.

A *protocol* is what a junction template (:mod:`topsize.simulate.junctions`, :mod:`topsize.performance.templates`),
the generated kernels and the metrics (:mod:`topsize.simulate.metrics`) call on a component module bound to one
of its roles: the names below, each a compiled function (or, for the ``F_*`` names, an integer failure code the
template reads). The registry checks every component module against its protocol's table when it loads
(:func:`check`), so a module that misses a function is refused by name there, not by numba at compile time.

A *controller role* is what a supervisory controller (:mod:`topsize.controllers`) asks of a placeholder's
component ("a battery as storage_1"); a component lists the roles it can fill (``ComponentSpec.fills``) and the
controllers read only those, never component names.
"""

from __future__ import annotations

from types import ModuleType

from topsize.components.part_catalogue import KINDS, MODULE_KINDS
from topsize.errors import TopsizeError
from topsize.lifecycle.params import LifecycleParams

_EVERY = {"initial": "(record) -> its state at the start", "valid": "(record) -> whether the design's record is usable"}
_CHARGE = {
    "lowest": "(record) -> its state at the lowest operating charge (performance figures)",
    "observe": "(record, state) -> its charge as a share of its usable window",
    "nominal": "(record, state) -> the state an optimal energy management tables its costs at",
    "level_bounds": "(record) -> (lowest, highest) charge level an optimal energy management may use",
    "transit": "(record, level, power) -> the charge level after one step at that power",
    "transit_grid": "(record, lowest level, level step, levels) -> what transit computes from the level alone, per "
                    "level of the grid",
    "transit_levels": "(record, grid, power, out) -> transit's level after one step from every level of the grid "
                      "(NaN where infeasible)",
    "transit_powers": "(record, level, powers, out, chemical out) -> transit from one level at each of several powers "
                      "(level NaN where infeasible)",
}

PROTOCOLS: dict[str, dict[str, str]] = {
    "engine": {**_EVERY,
               "max_torque_nm": "(record, speed) -> full-load torque", "run": "(record, state, torque, speed, idling, "
               "clutch loss, alternator loss) -> (state, flow)", "stopped": "(state) -> (state, flow) with the engine off",
               "refill_j_per_j": "(components) -> fuel energy per joule of shaft energy at its best efficiency"},
    "machine": {**_EVERY,
                "max_torque_nm": "(record, speed) -> motoring torque limit",
                "regen_torque_limit_nm": "(record, speed) -> regenerating torque limit",
                "electrical_power_w": "(record, torque, speed) -> electrical power at its terminals",
                "run": "(record, state, torque, speed) -> (state, flow)",
                "refill_j_per_j": "(components) -> shaft energy per joule put back into the storage"},
    "electric_store": {**_EVERY, **_CHARGE,
                       "limits": "(record, state) -> (lowest, highest) terminal power",
                       "current_limits": "(record, state) -> (charging, discharging) current limits",
                       "current_for_terminal_power": "(record, state, power) -> current",
                       "run": "(record, state, terminal power) -> (state, flow, failure code)",
                       "deficit_j": "(prepared record, final states) -> energy it ended short of its start (J)"},
    "fuel_store": {**_EVERY, "limits": "(record, state) -> (lowest, highest) fuel power",
                   "run": "(record, state, fuel power) -> (state, flow, failure code)"},
    "mechanical_store": {**_EVERY, **_CHARGE, "run": "(record, state, requested wheel power) -> (state, flow)"},
    "bus_source": {**_EVERY,
                   "output_bounds": "(record, state, store lowest, store highest) -> its bus power bounds this step",
                   "span": "(record, store lowest, store highest) -> its whole output range",
                   "unconstrained": "(record, state, power) -> its state at that power, its ramp aside",
                   "rated_w": "(record, store highest) -> what it can supply at most",
                   "best_w": "(record) -> its best-efficiency output",
                   "run": "(record, state, output power) -> (state, flow, input power)",
                   "refill_j_per_j": "(components) -> input energy per joule it delivers, at its best efficiency",
                   "F_RAMP": "its failure code for a ramp it cannot follow (0: none)"},
    "electric_link": {**_EVERY, "to_bus": "(record, source power) -> bus power",
                      "to_source": "(record, bus power) -> source power", "run": "(record, state, bus power) -> (state, flow)",
                      "refill_j_per_j": "(components) -> source energy per joule reaching the bus"},
    "gearbox": {**_EVERY, "run": "(state, gear, loss) -> (state, flow)",
                "converter_pump": "(turbine speed, turbine torque, ...) -> (pump speed, pump torque) of its converter"},
    "reduction": {**_EVERY, "run": "(state, loss) -> (state, flow)"},
    "planetary": {**_EVERY,
                  "generator_power_w": "(record, torque, speed) -> the generator's electrical power",
                  "generator_max_torque_nm": "(record, speed) -> the generator's torque limit",
                  "best_speed_rad_s": "(record, power) -> the engine speed of its best line at that power",
                  "sun_speed_rad_s": "(record, engine speed, ring speed) -> generator speed",
                  "engine_speed_range": "(record, ring speed) -> engine speeds the generator allows",
                  "run": "(record, state, engine torque, engine speed, ring speed, final-drive loss) -> "
                         "(state, flow, generator power)",
                  "refill_j_per_j": "(components) -> fuel energy per joule put back into the storage",
                  "F_GENERATOR_SPEED": "its failure code for a generator over its speed limit"},
    "generator_clutch": {**_EVERY,
                         "generator_power_w": "(record, torque, speed) -> the generator's electrical power",
                         "generator_max_torque_nm": "(record, speed) -> the generator's torque limit",
                         "generator_torque_nm": "(record, engine torque) -> the generator's, through its gear",
                         "engine_torque_limit_nm": "(record, engine speed) -> the engine torque the generator reacts",
                         "spin_loss_w": "(record, speed) -> the unloaded generator's drag losses",
                         "best_speed_rad_s": "(record, power) -> the engine speed of its best line at that power",
                         "run": "(record, state, engine torque, engine speed, clutch closed, lock-up gear loss) -> "
                                "(state, flow, generator power)",
                         "refill_j_per_j": "(components) -> fuel energy per joule put back into the storage"},
}
"""Protocol -> the names its component modules provide, each with what it takes and gives."""

CATALOGUE_MODULES = {"catalogue_module_size": "(choice, components, component) -> one module's size (its size key's "
                                              "unit), for a component chosen from a catalogue of modules"}
"""What a component whose catalogue kind is one of modules (``battery_module`` ...) provides besides."""

CONTROLLER_ROLES: dict[str, str] = {
    "watched battery": "an electrochemical store whose state of charge a rule-based controller watches and refills",
    "energy battery": "a battery sized for range (a plug-in series hybrid's)",
    "power buffer": "a store of little energy and much power that takes the transients (an ultracapacitor)",
    "switched source": "a bus source that runs at its best point or not at all (an APU)",
    "following source": "a fuelled bus source that follows a power request (an APU, a fuel cell)",
    "smoothed source": "a bus source that can follow a smoothed demand (a fuel cell, a DC/DC converter)",
    "kinetic store": "a mechanical store on the torque bus that assists and recovers braking power (a flywheel)",
    "assist machine": "an electrical machine that acts on the torque bus beside an engine",
    "power split": "a planetary gear set that splits the engine's power between the wheels and a generator",
    "two-motor drive": "a generator on the engine and a lock-up clutch from the engine to the wheels",
}
"""The roles a supervisory controller may ask a placeholder's component to fill, by name."""


def check(spec, module: ModuleType | None = None) -> None:
    """Refuse ``spec`` (a :class:`~topsize.components.base.ComponentSpec`) when its module misses a name of its
    protocol's table, or it declares an unknown protocol, catalogue kind or controller role."""
    module = module or spec.module
    where = f"component '{spec.name}' ({module.__name__})"
    if spec.protocol not in PROTOCOLS:
        raise TopsizeError(f"{where}: unknown protocol '{spec.protocol}'; known: {', '.join(PROTOCOLS)}.")
    needed = dict(PROTOCOLS[spec.protocol])
    if spec.catalogue in MODULE_KINDS:
        needed.update(CATALOGUE_MODULES)
    for name, what in needed.items():
        value = getattr(module, name, None)
        fits = isinstance(value, int) if name.startswith("F_") else callable(value)
        if not fits:
            kind = "failure code" if name.startswith("F_") else "function"
            raise TopsizeError(f"{where} does not provide the {spec.protocol} protocol: {kind} '{name}' {what} is "
                               f"missing.")
    unknown = [role for role in spec.fills if role not in CONTROLLER_ROLES]
    if unknown:
        raise TopsizeError(f"{where}: unknown controller role {', '.join(repr(r) for r in unknown)}; known: "
                           f"{', '.join(CONTROLLER_ROLES)}.")
    if spec.catalogue is not None and spec.catalogue not in KINDS:
        raise TopsizeError(f"{where}: unknown catalogue kind '{spec.catalogue}'; known: {', '.join(KINDS)}.")
    _check_production(spec, where)


def _check_production(spec, where: str) -> None:
    """A production rule names an existing ``lifecycle`` factor (or computes its own), and a mass part."""
    production = spec.production
    if production is None:
        return
    if spec.mass_part is None:
        raise TopsizeError(f"{where}: declares a life-cycle production but no mass part it would price.")
    if production.kg_co2e is None and production.factor not in LifecycleParams.model_fields:
        raise TopsizeError(f"{where}: life-cycle production factor '{production.factor}' is no field of the lifecycle "
                           f"section; known: {', '.join(LifecycleParams.model_fields)}.")
