"""What a shared supply shows in the Rerun viewer: a ``supply`` tab of plots.

Pressure at the P ports and at the pump node, pump flow against the HDUs'
draw, the pump's hydraulic power and the accumulator's oil, from the
signals `legsim.sim.supply_link.SUPPLY_SIGNALS`; a rig on the ideal supply
shows no tab.
"""

from __future__ import annotations

import dataclasses

from legsim.config.record import Config
from legsim.hydraulics.params import L_PER_MIN
from legsim.viewer.recording import PlotGroup, RecordingLayout, Series

BLUE, ORANGE, GREEN, RED, GREY = ((31, 119, 180), (255, 127, 14), (44, 160, 44),
                                  (214, 39, 40), (127, 127, 127))


def supply_plots(cfg: Config) -> tuple[PlotGroup, ...]:
    """The supply's plots; the set point and precharge of ``cfg`` in the pressure title."""
    ps, pre = cfg["supply.set_point"], cfg["supply.precharge"]
    return (
        PlotGroup(f"Supply pressure [MPa] (set point {ps / 1e6:g}, precharge {pre / 1e6:g})",
                  "plots/supply/pressure", (
                      Series("supply.p_s", "p_s at the P ports [MPa]", 1e-6, BLUE),
                      Series("supply.p", "pump node [MPa]", 1e-6, GREY)), min_span=4.0),
        PlotGroup(f"Supply flows [l/min] (pump limit "
                  f"{cfg['supply.pump_flow_limit'] / L_PER_MIN:g})", "plots/supply/flow", (
                      Series("supply.Q_draw", "Q_draw, the HDUs [l/min]", 1.0 / L_PER_MIN, RED),
                      Series("supply.Q_pump", "Q_pump [l/min]", 1.0 / L_PER_MIN, GREEN))),
        PlotGroup("Hydraulic power [kW]", "plots/supply/power", (
            Series("supply.power", "pump p Q_pump [kW]", 1e-3, ORANGE),)),
        PlotGroup("Accumulator oil [l]", "plots/supply/accumulator", (
            Series("supply.V_acc", "V_oil [l]", 1e3, BLUE),), min_span=0.05),
    )


def with_supply_tab(layout: RecordingLayout, cfg: Config) -> RecordingLayout:
    """``layout`` with a ``supply`` tab first among its tabs if ``supply.model = "shared"``."""
    if cfg["supply.model"] != "shared":
        return layout
    return dataclasses.replace(layout, plot_tabs=(("supply", supply_plots(cfg)),
                                                  *layout.plot_tabs))
