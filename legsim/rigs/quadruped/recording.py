"""What a quadruped run shows in the Rerun viewer.

The robot with its twelve cylinders, a ground-reaction arrow per foot, the
trunk's plots and a tab per leg.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr

from legsim.rigs.quadruped.legs import JOINTS, LEG_NAMES
from legsim.rigs.quadruped.signals import TRUNK
from legsim.viewer.recording import TIMELINE, PlotGroup, RecordingLayout, Series
from legsim.viewer.scene3d import CylinderVisual, log_cylinders, log_moving_bodies

GROUND_FORCE_SCALE = 1.5e-4
"""Length of a ground-reaction arrow per newton [m/N] (a quarter of the weight, 311 N, is
47 mm; the drop's 2400 N peak 0.36 m, below the hips)."""

BLUE, ORANGE, GREEN, RED, GREY, PURPLE = ((31, 119, 180), (255, 127, 14), (44, 160, 44),
                                          (214, 39, 40), (127, 127, 127), (148, 103, 189))
JOINT_COLORS = {"haa": PURPLE, "hip": BLUE, "knee": GREEN}


def cylinder_visuals(rig: Any) -> tuple[CylinderVisual, ...]:
    """Barrel and rod of each of the twelve cylinders."""
    out = []
    for leg in rig.statics.legs:
        g = leg.planar
        for j in JOINTS:
            lmin = leg.haa_retracted_length if j == "haa" else g.retracted_length(j)
            stroke = leg.haa_stroke if j == "haa" else g.stroke(j)
            out.append(CylinderVisual(f"{leg.name}_{j}_cylinder", f"{leg.name}_{j}_cyl_base",
                                      f"{leg.name}_{j}_cyl_rod", barrel_length=lmin - 0.01,
                                      rod_length=stroke + 0.03, barrel_radius=0.018,
                                      rod_radius=0.007))
    return tuple(out)


def _bodies() -> tuple[str, ...]:
    return ("trunk", *(f"{n}_{b}" for n in LEG_NAMES for b in ("hip", "thigh", "shank")))


def _leg_tab(n: str, rig: Any) -> tuple[str, tuple[PlotGroup, ...]]:
    u_max = rig.params[f"{n}.knee"].command_max
    return n, (
        PlotGroup(f"{n} ground force [N]", f"plots/{n}/force", (
            Series(f"{n}.foot.fz", "f_z [N]", 1.0, RED),
            Series(f"{n}.foot.fx", "f_x [N]", 1.0, BLUE),
            Series(f"{n}.foot.fy", "f_y [N]", 1.0, ORANGE),
            Series(f"{n}.foot.stance", "stance planned [x 100 N]", 100.0, GREY))),
        PlotGroup(f"{n} pistons [mm]", f"plots/{n}/piston", tuple(
            s for j in JOINTS for s in (
                Series(f"{n}.{j}.x_p", f"{j} x_p [mm]", 1e3, JOINT_COLORS[j]),
                Series(f"{n}.{j}.x_r", f"{j} x_r [mm]", 1e3, GREY)))),
        PlotGroup(f"{n} load pressures [MPa]", f"plots/{n}/pressure", tuple(
            s for j in JOINTS for s in (
                Series(f"{n}.{j}.p_1", f"{j} p_1 [MPa]", 1e-6, JOINT_COLORS[j]),
                Series(f"{n}.{j}.p_2", f"{j} p_2 [MPa]", 1e-6, ORANGE)))),
        PlotGroup(f"{n} valve commands [%]", f"plots/{n}/valve", tuple(
            Series(f"{n}.{j}.u", f"{j} u [%]", 100.0 / u_max, JOINT_COLORS[j]) for j in JOINTS)),
    )


def _eye(rig: Any) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """Camera: close on a standing robot; for a trot, far enough to see the whole path.

    The trot's camera also tracks the trunk where the viewer supports it
    (``RecordingLayout.track``; the headless viewer of the screenshots does not).
    """
    sec = rig.section
    if sec["gait"] != "trot":
        return (1.0, -1.9, 0.95), (0.0, 0.0, 0.35)
    span = max(1.0, abs(sec["speed"]) * max(0.0, rig.cfg["sim.duration"] - sec["speed_time"]))
    mid = 0.5 * span if sec["speed"] >= 0 else -0.5 * span
    return (mid + 0.15 * span, -0.7 * span - 1.2, 0.3 * span + 0.7), (mid, 0.0, 0.3)


def quad_layout(rig: Any) -> RecordingLayout:
    """3D robot; plots of the trunk; a tab per leg (forces, pistons, pressures, valves).

    ``rig`` is the run's `legsim.rigs.quadruped.analysis.QuadAnalysis`.
    """
    model = rig.model
    cylinders = cylinder_visuals(rig)
    radius = rig.statics.legs[0].planar.foot_radius
    sec = rig.section

    def scene(rec: rr.RecordingStream, signals: dict[str, np.ndarray],
              times: rr.TimeColumn) -> None:
        t = signals["t"]
        qpos = np.column_stack([signals[k] for k in TRUNK[:7]]
                               + [signals[f"{n}.{j}.q"] for n in LEG_NAMES for j in JOINTS])
        log_moving_bodies(rec, model, qpos, _bodies(), times)
        log_cylinders(rec, model, qpos, cylinders, times)
        x0, x1 = float(np.min(signals["trunk.x"])) - 1.5, float(np.max(signals["trunk.x"])) + 1.5
        rec.log("scene/floor", rr.Boxes3D(half_sizes=[[0.5 * (x1 - x0), 1.5, 0.002]],
                                          centers=[[0.5 * (x0 + x1), 0.0, -0.002]],
                                          colors=[[170, 180, 190]], fill_mode="solid"),
                static=True)
        n = t.size
        for leg in LEG_NAMES:
            vec = np.column_stack([signals[f"{leg}.foot.f{a}"] for a in "xyz"])
            org = np.column_stack([signals[f"{leg}.foot.{a}"] for a in "xyz"])
            org[:, 2] -= radius
            path = f"scene/ground_reaction/{leg}"
            rec.log(path, rr.Arrows3D.from_fields(colors=[RED], radii=0.012), static=True)
            rec.send_columns(path, indexes=[times], columns=rr.Arrows3D.columns(
                vectors=vec * GROUND_FORCE_SCALE, origins=org))
        if sec["lost_leg"] != "none" and sec["leg_loss_time"] <= t[-1]:
            rec.set_time(TIMELINE, duration=float(sec["leg_loss_time"]))
            i = int(np.searchsorted(t, sec["leg_loss_time"]))
            p = [signals[f"{sec['lost_leg']}.foot.{a}"][min(i, n - 1)] for a in "xy"]
            rec.log("scene/hole", rr.Boxes3D(half_sizes=[[0.12, 0.12, 0.004]],
                                             centers=[[p[0], p[1], 0.0]],
                                             colors=[[20, 20, 20]], fill_mode="solid"))
            rec.reset_time()

    plots = (
        PlotGroup("Trunk height [mm]", "plots/trunk/height", (
            Series("trunk.z", "trunk z [mm]", 1e3, BLUE),
            Series("est.height", "estimate [mm]", 1e3, GREY)), min_span=20.0),
        PlotGroup("Trunk attitude [deg]", "plots/trunk/attitude", (
            Series("trunk.roll", "roll [deg]", 180.0 / np.pi, BLUE),
            Series("trunk.pitch", "pitch [deg]", 180.0 / np.pi, ORANGE),
            Series("trunk.yaw", "yaw [deg]", 180.0 / np.pi, GREY)), min_span=2.0),
        PlotGroup("Trunk speed [m/s]", "plots/trunk/speed", (
            Series("trunk.vx", "v_x [m/s]", 1.0, BLUE),
            Series("est.vx", "v_x estimate [m/s]", 1.0, GREY),
            Series("v_des", "v_x reference [m/s]", 1.0, GREEN),
            Series("trunk.vy", "v_y [m/s]", 1.0, ORANGE)), min_span=0.2),
        PlotGroup("Ground forces, z [N]", "plots/trunk/ground", tuple(
            Series(f"{n}.foot.fz", f"{n} f_z [N]", 1.0, c)
            for n, c in zip(LEG_NAMES, (BLUE, ORANGE, GREEN, PURPLE), strict=True))
            + (Series("push_force_y", "push on trunk, y [N]", 1.0, RED),)),
    )
    return RecordingLayout(plots=plots, scene=scene,
                           scene_title="Hydraulic quadruped (ground reactions in red)",
                           eye=_eye(rig), plot_columns=1,
                           plot_tabs=tuple(_leg_tab(n, rig) for n in LEG_NAMES),
                           track="scene/trunk" if sec["gait"] == "trot" else None)
