"""A rig's HDUs on the shared supply, by its configuration (``supply.model``).

``supply.model = "ideal"`` (the default) leaves every HDU at its own constant
``supply_pressure``; ``"shared"`` feeds the HDUs a rig names from one
`legsim.hydraulics.supply.SharedSupply` with the ``supply.*`` parameters
(`legsim.sim.supply_link.SupplyLink`), whose signals the rig appends to its row.
"""

from __future__ import annotations

from collections.abc import Sequence

from legsim.config.key import ConfigError
from legsim.config.record import Config
from legsim.hydraulics.plant import HduActuator
from legsim.hydraulics.supply import SupplyParams
from legsim.sim.coupling import Coupling
from legsim.sim.supply_link import SupplyLink

SUPPLY_MODELS = ("ideal", "shared")
"""Values of ``supply.model``."""


def supply_params(cfg: Config) -> SupplyParams:
    """The ``supply.*`` parameters of a configuration; `ConfigError` naming a bad key."""
    return cfg.record("supply", SupplyParams)


def attach_supply(cfg: Config, coupling: Coupling,
                  hdus: Sequence[HduActuator]) -> SupplyLink | None:
    """Feed ``hdus`` from the shared supply if ``supply.model = "shared"``; else None.

    The HDUs' return pressure must be the supply's tank pressure
    (``supply.return_pressure``): one tank.
    """
    if cfg["supply.model"] != "shared":
        return None
    sp = supply_params(cfg)
    for h in hdus:
        if h.params.return_pressure != sp.return_pressure:
            raise ConfigError(f"supply.return_pressure = {sp.return_pressure:g} Pa differs "
                              f"from {h.name}.return_pressure = {h.params.return_pressure:g} "
                              "Pa: one tank, one pressure")
    link = SupplyLink(coupling, sp, hdus)
    coupling.attach_supply(link)
    return link
