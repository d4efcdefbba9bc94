"""``docs/leg_schools.md`` from the study's results (`legsim.tools.leg_schools.runs`)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from legsim.tools.leg_schools import runs as study

Results = dict[str, dict[str, Any]]


def still(o: dict[str, Any]) -> bool:
    """The leg stood still over the stance window (a completed run)."""
    return o["status"] == "completed" and o["force_std"] < study.STILL_FRACTION * o["weight"]


def _status(o: dict[str, Any]) -> str:
    return "" if o["status"] == "completed" else f" ({o['status']})"


def _when(message: str) -> str:
    """`` at t = ... s`` from a divergence message, or nothing."""
    m = re.search(r"at t = ([-+0-9.eE]+) s", message)
    return f" at {m.group(1)} s" if m else ""


def _figure(value: float, fmt: str, unit: str = "") -> str:
    """``value`` formatted, or "-" for a figure a run did not reach (NaN)."""
    return "-" if value != value else f"{value:{fmt}}{unit}"


def main_table(res: Results, weight: float) -> list[str]:
    """The table of every stiffness and school."""
    lines = ["| foot stiffness [N/m] | school | foot damping [N s/m] | ground std [N] | still "
             "| drop peak [N] | trapdoor peak hip / knee [m/s] | stalls hip / knee |",
             "|---|---|---|---|---|---|---|---|"]
    for k in study.STIFFNESSES_N_PER_M:
        for school in study.SCHOOLS:
            td, dr = res[f"trapdoor|{school}|{k:g}"], res[f"drop|{school}|{k:g}"]
            o = study.overrides(school, k, weight)
            d = o.get("leg.foot_damping_z")
            ds = f"{d:.0f}" if d is not None else "300 / 400 (default z / x)"
            lines.append(
                f"| {k:.0e} | {school} | {ds} | {td['force_std']:.1f} | "
                f"{'yes' if still(td) else 'no'} | {dr['peak_force']:.0f}{_status(dr)} | "
                f"{td['peak_speed'][0]:.2f} / {td['peak_speed'][1]:.2f}{_status(td)} | "
                f"{td['stalls'][0]} / {td['stalls'][1]} |")
    return lines


def findings(res: Results) -> list[str]:
    """The prose, generated from the numbers."""
    ks = study.STIFFNESSES_N_PER_M
    out = []
    for school in study.SCHOOLS:
        st = [k for k in ks if still(res[f"trapdoor|{school}|{k:g}"])]
        out.append(f"- **{school}** stands still at "
                   + (", ".join(f"{k:.0e}" for k in st) if st else "none of them") + " N/m.")
    soft = [k for k in ks if k <= 5e3]
    good = "force-impedance, enough D"
    ok = all(still(res[f"trapdoor|{good}|{k:g}"]) for k in soft)
    out.append(f"- The force school {'stands' if ok else 'does not stand'} still at 5e+03 N/m "
               "and below with enough damping" + (
                   ": its outer spring acts through a force loop, so the stiff rubber foot "
                   "is not inside a position loop's bandwidth (the cause of the paper's "
                   "bounce, `legsim/rigs/leg/keys.py` FOOT_STIFFNESS_NOTE)." if ok else "."))
    for k in soft:
        parts = []
        for school in study.SCHOOLS:
            o = res[f"trapdoor|{school}|{k:g}"]
            parts.append(f"{school} {sum(o['stalls'])}{_status(o)}")
        out.append(f"- Trapdoor at {k:.0e} N/m, stalls by the one rule: " + "; ".join(parts)
                   + ".")
    for k in ks:
        s, i = res[f"trapdoor|stiffness|{k:g}"], res[f"trapdoor|impedance|{k:g}"]
        if not i["status"] == s["status"] == "completed":
            continue
        faster = [f"{n} {i['peak_speed'][j]:.2f} vs {s['peak_speed'][j]:.2f} m/s"
                  for j, n in enumerate(("hip", "knee"))
                  if i["peak_speed"][j] > 1.05 * s["peak_speed"][j]]
        if faster:
            why = ("neither stood still before the trapdoor (ground std "
                   f"{s['force_std']:.0f} / {i['force_std']:.0f} N), so the return starts "
                   "from the bounce, not from rest" if not (still(s) or still(i))
                   else "both stood still")
            out.append(
                f"- At {k:.0e} N/m the paper's impedance returns *faster* than stiffness "
                f"alone ({', '.join(faster)}), which contradicts the paper (damping should "
                f"slow the release); here {why}.")
    return out


def zwidth_bounds(docs: Path) -> list[tuple[float, str]]:
    """The bench's force-impedance Z-width: (K [N/m], "stable from D" text) per row.

    From ``docs/compliance.md`` (written by ``python -m legsim.tools.compliance``); []
    if absent.
    """
    from legsim.tools.schools_table import md_table

    path = docs / "compliance.md"
    if not path.is_file():
        return []
    rows = md_table(path.read_text(encoding="utf-8"), "| K [N/m] | force-impedance")
    return [(float(r[0]), r[1]) for r in rows]


def damping_bound(gains: dict[str, dict[str, list[float]]],
                  bounds: list[tuple[float, str]]) -> list[str]:
    """Why little damping fails: the mapped cylinder gains against the bench's Z-width."""
    if not bounds:
        return []
    k = study.SENSITIVITY_STIFFNESS
    lo, ok = gains[f"force-impedance, low D|{k:g}"], gains[f"force-impedance, enough D|{k:g}"]
    kc = lo["K_c"][0]
    near = sorted(bounds, key=lambda b: abs(b[0] - kc))[:2]
    ds = [float(d) for _, d in near if d != "none"]

    def side(g: dict[str, list[float]]) -> str:
        d = g["D_c"][0]
        return ("below" if ds and d < min(ds) else "above" if ds and d > max(ds)
                else "within the spread of")
    return [
        "",
        f"Mapped to the cylinders at {k:.0e} N/m, the hip's spring is K = {kc:.3g} N/m and its "
        f"damper D = {lo['D_c'][0]:.3g} N s/m with low D, {ok['D_c'][0]:.3g} N s/m with enough "
        "(knee K = " f"{lo['K_c'][1]:.3g} N/m, D = {lo['D_c'][1]:.3g} / {ok['D_c'][1]:.3g}). "
        "The bench's Z-width of the force school (`docs/compliance.md`) is stable only above a "
        "least damping: from D = "
        + " and ".join(f"{d} N s/m at K = {kb:.3g} N/m" for kb, d in near)
        + f". The low damping lies {side(lo)} that bound and the enough damping "
        f"{side(ok)} it: the force school's spring needs a damper to stay passive with the "
        "force loop's lag (a guide, not a proof: the bench HDU and its load mass are not the "
        "leg's)."]


def sensitivity_table(res: Results) -> list[str]:
    """Stance std at `SENSITIVITY_STIFFNESS` under ideal, lab and lab + mismatch."""
    k = study.SENSITIVITY_STIFFNESS
    lines = ["| school | ideal std [N] | lab std [N] | lab + mismatch std [N] |",
             "|---|---|---|---|"]
    for school in study.SCHOOLS:
        cells = []
        for kind in ("trapdoor", "lab", "mismatch"):
            o = res[f"{kind}|{school}|{k:g}"]
            cells.append(f"{o['force_std']:.1f}{' still' if still(o) else ''}{_status(o)}")
        lines.append(f"| {school} | " + " | ".join(cells) + " |")
    for sc in study.SCHOOLS:
        lines += lab_drop_lines(res, sc, k)
    same = [sc for sc in study.SCHOOLS
            if res[f"lab|{sc}|{k:g}"]["force_std"] == res[f"mismatch|{sc}|{k:g}"]["force_std"]]
    if same:
        lines += ["", "The model mismatch leaves " + ", ".join(same) + " bit for bit unchanged "
                  "(the same std to the last digit)."]
    return lines


def _air(res: Results, name: str) -> str:
    o = res[name]
    st = "" if o["status"] == "completed" else f" ({o['status']})"
    return f"{o['extra']['air_peak_speed']:.3f} m/s{st}"


def _coarse(res: Results, name: str) -> str:
    """A run's status, and why it diverged: the swing emptying a chamber at the coarse step."""
    o = res[name]
    if o["status"] == "completed":
        return f"completes ({o['extra']['air_peak_speed']:.3f} m/s)"
    return (f"{o['status']} ({o['message'][:60]}...): the swing empties a knee chamber to "
            "the cavitation floor, which that step undershoots")


def lab_drop_lines(res: Results, sc: str, k: float) -> list[str]:
    """The force school's `leg-drop` under the lab sensors: the swing in the air and its cure."""
    import math

    from controllers.force_calibration import leakage_pole
    from controllers.velocity_compensation import compensation_cutoff, damping_drain
    from legsim.scenario.files import load_scenario

    key = f"|{sc}|{k:g}"
    if f"cylinder-lab-drop{key}" not in res or f"novc-lab-drop{key}" not in res:
        return []
    p = load_scenario("leg-drop", {}).hdu_params("knee")
    fc = compensation_cutoff(p, 1e-3, 1, 100.0)
    drain, f_drain = damping_drain(p, 1e-3, 1, 100.0, math.inf)
    after, _ = damping_drain(p, 1e-3, 1, 100.0, fc)
    parts = []
    for space in ("cylinder", "foot"):
        o = res[f"{space}-lab-drop{key}"]
        parts.append(f"in {space} space {o['status']}, largest piston speed in the air before "
                     f"touchdown {o['extra']['air_peak_speed']:.3f} m/s, peak ground force "
                     f"{o['peak_force']:.0f} N")
    un = {s_: res[f"{s_}-unfiltered-lab-drop{key}"]["extra"]["air_peak_speed"]
          for s_ in ("cylinder", "foot")}
    cyl = res[f"cylinder-lab-drop{key}"]["extra"]["air_peak_speed"]
    return ["", (
        f"{sc}, `leg-drop` under the lab sensors, the compensation's velocity low-passed at "
        f"{fc:.1f} Hz (the leg's `compensation_lowpass`, the rule of "
        "`controllers.velocity_compensation`): " + "; ".join(parts) + ". At the default "
        f"1e-4 s step: cylinder space {_air(res, f'cylinder-coarse-lab-drop{key}')}, foot "
        f"space {_air(res, f'foot-coarse-lab-drop{key}')}. Without that low-pass: cylinder "
        f"space {_air(res, f'cylinder-unfiltered-lab-drop{key}')}, foot space "
        f"{_air(res, f'foot-unfiltered-lab-drop{key}')}, foot space at 1e-4 s "
        f"{_coarse(res, f'foot-coarse-unfiltered-lab-drop{key}')}. With "
        f"ideal sensors (no low-pass: a velocity read directly) {_air(res, f'drop{key}')}; "
        f"under the lab sensors without compensation {_air(res, f'novc-lab-drop{key}')}, with "
        f"the plant's velocity {_air(res, f'plantv-lab-drop{key}')}. "
        + (f"The unfiltered swing ({un['cylinder'] / max(cyl, 1e-9):.0f} times the "
           "filtered one in cylinder space) is the links' oil-column mode in the air pumped by "
           "the compensation: its velocity (the displacement differentiated, low-passed at "
           "100 Hz, one sample late) and the valve lag it more than 180 deg from about 86 Hz "
           f"on, where it drains up to {drain:.0f} 1/s of damping from that mode (at "
           f"{f_drain:.0f} Hz) against the {leakage_pole(p):.0f} 1/s the leakage gives it; "
           f"the low-pass cuts the drain to {after:.0f} 1/s. "
           if un["cylinder"] > 10.0 * cyl else "The low-pass changes little here. ")
        + ("Foot space keeps a smaller swing of its own (without compensation "
           f"{_air(res, f'foot-novc-lab-drop{key}')}): its forces mix both HDUs' delayed, "
           "differentiated velocities through J^T."
           if res[f"foot-lab-drop{key}"]["extra"]["air_peak_speed"] > 3.0 * cyl else ""))]


def switch_table(res: Results, kind: str = "switch") -> list[str]:
    """The hybrid switch against no switch on ``leg-switch`` (``kind``: ideal or lab runs)."""
    lines = ["| control on leg-switch | first landing peak [N] | second landing peak [N] "
             "| stance std 0.6-1.0 s [N] | peak hip / knee [m/s] | stalls | chatter | switches |",
             "|---|---|---|---|---|---|---|---|"]
    for name, label in (("hybrid", "position in the air, force-impedance on the ground"),
                        ("force-impedance", "force-impedance throughout"),
                        ("impedance", "the paper's impedance throughout")):
        o = res[f"{kind}|{name}"]
        e = o["extra"]
        lines.append(
            f"| {label}{_status(o)} | {_figure(e['first_peak_force'], '.0f')} | "
            f"{_figure(e['second_peak_force'], '.0f')} | "
            f"{_figure(e['stance_std_late'], '.1f')} | "
            f"{o['peak_speed'][0]:.2f} / {o['peak_speed'][1]:.2f} | {sum(o['stalls'])} | "
            f"{o['chatter']} | {e['switches'] if name == 'hybrid' else '-'} |")
    return lines


def switch_findings(res: Results) -> list[str]:
    """The switch against no switch, in words."""
    out = []
    for kind, sens in (("switch", "ideal"), ("switch-lab", "lab")):
        h, f, p = (res[f"{kind}|{n}"] for n in ("hybrid", "force-impedance", "impedance"))
        he, pe = h["extra"], p["extra"]
        out.append(
            f"- {sens} sensors: the hybrid {h['status']}, first landing "
            f"{he['first_peak_force']:.0f} N against {pe['first_peak_force']:.0f} N for the "
            f"paper's impedance ({p['status']}"
            + ("" if p["status"] == "completed" else _when(p["message"]))
            + f"), stance std {he['stance_std_late']:.1f} N against "
            + (f"{pe['stance_std_late']:.1f} N" if pe["stance_std_late"] == pe["stance_std_late"]
               else "none (no stance to measure)")
            + f", peak knee speed {h['peak_speed'][1]:.2f} against "
            f"{p['peak_speed'][1]:.2f} m/s, stalls {sum(h['stalls'])} / {sum(p['stalls'])}; "
            f"{he['switches']} switches (3 for touchdown, lift-off, touchdown"
            + ("" if he["switches"] <= 3 else ": the others are the foot bouncing across the "
               "30 / 10 N thresholds at a landing")
            + f"). Force-impedance without the switch: {f['status']}"
            + (f" ({f['message'][:80]})" if f["message"] else "") + ".")
    return out


def report(res: Results, weight: float, gains: dict[str, dict[str, list[float]]],
           bounds: list[tuple[float, str]]) -> str:
    """The study as Markdown."""
    s = study
    lines = [
        "# The leg under both schools of compliance",
        "",
        "Generated by `python -m legsim.tools.leg_schools`; do not edit.",
        "",
        f"Supported weight W = {weight:.1f} N (m = W / g = {weight / s.G:.2f} kg). Physics "
        f"step {s.TIMESTEP_S:g} s for every run, ideal sensors unless stated. *Still*: the ground "
        f"force's standard deviation over {s.STANCE_WINDOW_S[0]}-{s.STANCE_WINDOW_S[1]} s of "
        "`leg-trapdoor` (standing on the ground until its trapdoor opens at 0.3 s: a "
        f"`leg-stance` without pulses) below {study.STILL_FRACTION:.0%} of W "
        f"({s.STILL_FRACTION * weight:.1f} N). *Drop peak*: the peak ground force of `leg-drop` "
        "(0.2 m). *Trapdoor*: the largest piston speed after the ground vanishes (carriage "
        "clamped) and the stalls by the one rule (`legsim/analysis/stall.py`: above 0.3 of "
        "the no-load speed, 0.453 m/s on the leg's HDUs, for more than 20 ms). The force "
        "school's foot damping is a ratio of critical damping on m: "
        f"{s.LOW_DAMPING_RATIO:g} (*low D*) and {s.ENOUGH_DAMPING_RATIO:g} (*enough D*); its "
        "gains are the calibrated ones (`controllers/force_calibration.py`), its gravity "
        "compensation the holding forces as feedforward (`leg.preload`), cylinder space "
        "(`leg.impedance_space` default). The paper's modes run at the leg's defaults.",
        "",
        *main_table(res, weight),
        "",
        "## Findings",
        "",
        *findings(res),
        "",
        "Where the force school stalls with little damping it is not the release itself: the "
        "light leg, alone in the air, swings on the rendered spring, and with the force loop's "
        "lag the swing grows until the valves saturate (a stall by the rule 0.1-0.3 s after "
        "the trapdoor, the run often ending at a stroke end); with enough damping it settles.",
        *damping_bound(gains, bounds),
        "",
        f"## Sensitivity at {study.SENSITIVITY_STIFFNESS:.0e} N/m",
        "",
        "Ground-force std over the stance window under the ideal sensors, the `lab` sensors "
        "and the lab sensors with the controller's model wrong by "
        + ", ".join(f"{k} {v:+.0%}" for k, v in study.MISMATCH.items()) + ".",
        "",
        *sensitivity_table(res),
        "",
        "## The switch (`leg-switch`)",
        "",
        "The task: the carriage released with the foot 0.2 m up (swing in the air), landing "
        "at 5e3 N/m foot stiffness and 400 N s/m damping, standing, then at 1.0 s a 700 N "
        "upward pull on the carriage for 0.15 s lifts the leg off (lift-off), and it lands "
        "again. The hybrid runs the position mode in the air and switches to force-impedance "
        "when the measured foot force exceeds 30 N, back below 10 N. The same task without a "
        "switch: force-impedance throughout, and the paper's impedance throughout.",
        "",
        "Ideal sensors:",
        "",
        *switch_table(res),
        "",
        "Lab sensors:",
        "",
        *switch_table(res, "switch-lab"),
        "",
        *switch_findings(res),
    ]
    return "\n".join(lines) + "\n"
