"""The README's "which school where" table, from the saved outputs of two doc tools.

Reads ``docs/compliance.md`` (written by ``python -m legsim.tools.compliance``:
Z-width, rendered impedance, release) and ``docs/leg_schools.json`` (written by
``python -m legsim.tools.leg_schools``); reruns nothing. Every number is theirs.
"""

from __future__ import annotations

import json
from pathlib import Path

PAPER_LEG = "impedance"
FORCE_LEG = "force-impedance, enough D"
FORCE_LOW = "force-impedance, low D"


def md_table(text: str, header_start: str) -> list[list[str]]:
    """The body rows (cells stripped) of the Markdown table whose header starts so."""
    lines = text.splitlines()
    for i, ln in enumerate(lines):
        if ln.startswith(header_start):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip().strip("|").split("|")])
            return rows
    raise ValueError(f"no table starting {header_start!r}")


def _k_range(rows: list[list[str]], col: int) -> str:
    ks = [(r[0], r[col]) for r in rows if r[col] != "none"]
    if not ks:
        return "none"
    ds = [d for _, d in ks]
    return f"{ks[0][0]} to {ks[-1][0]} N/m (D {{}} {ds[0]} to {ds[-1]} N s/m)"


def bench_rows(text: str) -> list[tuple[str, str, str]]:
    """(quantity, paper, force) from ``docs/compliance.md``."""
    z = md_table(text, "| K [N/m] | force-impedance")
    rows = [("bench: stable stiffness (Z-width, K 1e4-1e7 N/m, lab sensors)",
             _k_range(z, 2).format("up to"), _k_range(z, 1).format("from"))]
    r = md_table(text, "| school, set |")
    head = ["0.5 Hz", "1 Hz", "2 Hz", "5 Hz", "10 Hz", "20 Hz", "30 Hz"]
    i2, i10 = head.index("2 Hz") + 1, head.index("10 Hz") + 1
    for label in ("set 1", "soft"):
        p = next(x for x in r if x[0].startswith(f"paper, {label}"))
        f = next(x for x in r if x[0].startswith(f"force, {label}"))
        name = p[0].split(", ", 1)[1]
        rows.append((f"bench: rendering error, magnitude / phase [deg] at 2 Hz; 10 Hz, {name}",
                     f"{p[i2]}; {p[i10]}", f"{f[i2]}; {f[i10]}"))
    rel = md_table(text, "| release | sensors |")
    soft = [x for x in rel if x[0].startswith("soft") and x[1] == "lab"]
    if soft:
        p = next(x for x in soft if x[2] == "paper")
        f = next(x for x in soft if x[2] == "force")
        rows.append((f"bench: release stalls, {soft[0][0]} (lab sensors)", p[4], f[4]))
    return rows


def leg_rows(data: dict) -> list[tuple[str, str, str]]:
    """(quantity, paper, force) from ``docs/leg_schools.json``."""
    res, ks, frac = data["results"], data["stiffnesses_N_per_m"], data["still_fraction"]
    w = data["weight_N"]

    def still(school: str) -> str:
        st = [k for k in ks if res[f"trapdoor|{school}|{k:g}"]["status"] == "completed"
              and res[f"trapdoor|{school}|{k:g}"]["force_std"] < frac * w]
        return ", ".join(f"{k:.0e}" for k in st) + " N/m" if st else "none"

    def drop(school: str) -> str:
        return " / ".join(f"{res[f'drop|{school}|{k:g}']['peak_force']:.0f}"
                          + ("" if res[f"drop|{school}|{k:g}"]["status"] == "completed" else "*")
                          for k in ks)

    def stalls(school: str, k: float) -> str:
        return str(sum(res[f"trapdoor|{school}|{k:g}"]["stalls"]))

    soft = 5e3
    sens = " / ".join
    extra = []
    air = res.get(f"cylinder-lab-drop|{FORCE_LEG}|{soft:g}")
    novc = res.get(f"novc-lab-drop|{FORCE_LEG}|{soft:g}")
    un = res.get(f"cylinder-unfiltered-lab-drop|{FORCE_LEG}|{soft:g}")
    if air is not None and novc is not None:
        extra.append((f"leg: largest piston speed in the air before the drop's touchdown at "
                      f"{soft:.0e} N/m, lab sensors [m/s]", "not run",
                      f"{air['extra']['air_peak_speed']:.3f} (compensation low-passed by "
                      "the rule; without the low-pass "
                      + (f"{un['extra']['air_peak_speed']:.3f}, " if un else "")
                      + f"without compensation {novc['extra']['air_peak_speed']:.3f})"))
    if "switch-lab|hybrid" in res:
        h, f, p = (res[f"switch-lab|{n}"] for n in ("hybrid", "force-impedance", "impedance"))
        extra.append(("leg: `leg-switch` (drop, lift-off, landing) under the lab sensors",
                      f"impedance throughout: {p['status']}",
                      f"throughout: {f['status']}; hybrid (position in the air): "
                      f"{h['status']}, stance std {h['extra']['stance_std_late']:.1f} N"))
    rows = [
        (f"leg: stands still (of {', '.join(f'{k:.0e}' for k in ks)} N/m; std < "
         f"{frac:.0%} W)", still(PAPER_LEG), still(FORCE_LEG)),
        ("leg: drop peak ground force at " + " / ".join(f"{k:.0e}" for k in ks) + " N/m [N]",
         drop(PAPER_LEG), drop(FORCE_LEG)),
        (f"leg: trapdoor stalls at {soft:.0e} N/m", f"{stalls(PAPER_LEG, soft)} (stiffness "
         f"{stalls('stiffness', soft)})", f"{stalls(FORCE_LEG, soft)} (low D: "
         f"{stalls(FORCE_LOW, soft)})"),
        (f"leg: stance std at {soft:.0e} N/m, ideal / lab / lab + model mismatch [N]",
         sens(f"{res[f'{kd}|{PAPER_LEG}|{soft:g}']['force_std']:.1f}"
              for kd in ("trapdoor", "lab", "mismatch")),
         sens(f"{res[f'{kd}|{FORCE_LEG}|{soft:g}']['force_std']:.1f}"
              for kd in ("trapdoor", "lab", "mismatch"))),
    ]
    return rows + extra


def schools_table(root: Path) -> str:
    """The Markdown table (or what to run to make it)."""
    comp, leg = root / "docs" / "compliance.md", root / "docs" / "leg_schools.json"
    if not comp.is_file() or not leg.is_file():
        return ("(run `python -m legsim.tools.compliance` and "
                "`python -m legsim.tools.leg_schools`)")
    rows = bench_rows(comp.read_text(encoding="utf-8"))
    rows += leg_rows(json.loads(leg.read_text(encoding="utf-8")))
    out = ["| | the paper's school (position-based impedance) | the force school "
           "(force-impedance) |", "|---|---|---|"]
    out += [f"| {q} | {p} | {f} |" for q, p, f in rows]
    out += ["", "From `docs/compliance.md` (bench: the paper's sets, the soft set K = 1e5 N/m, "
            "D = 5e3 N s/m) and `docs/leg_schools.md` (leg: the paper's impedance at the leg's "
            "default damping; the force school at damping ratio 0.5, *low D* 0.05). LC: a "
            "limit cycle at that frequency; *: the run diverged (its peak up to then)."]
    return "\n".join(out)
