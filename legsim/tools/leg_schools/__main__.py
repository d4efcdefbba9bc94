"""``python -m legsim.tools.leg_schools``: run the leg study, write its report and data."""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from legsim.outputs.files import atomic_write_text
from legsim.resources import docs_output
from legsim.tools.leg_schools import runs
from legsim.tools.leg_schools.report import report, zwidth_bounds


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study and write ``docs/leg_schools.md`` and ``docs/leg_schools.json``."""
    p = argparse.ArgumentParser(prog="python -m legsim.tools.leg_schools",
                                description=__doc__)
    p.add_argument("--out", type=Path, default=None,
                   help="report path (default docs/leg_schools.md of the checkout); the data "
                   "goes beside it with the suffix .json")
    p.add_argument("--jobs", type=int, default=None, help="worker processes (default: cores)")
    a = p.parse_args(argv)
    a.out = docs_output(a.out, p.prog, "leg_schools.md")
    if a.out is None:
        return 2
    t0 = time.perf_counter()
    weight = runs.supported_weight()
    res = runs.run_all(runs.tasks(weight), a.jobs)
    gains = runs.mapped_gains(weight)
    atomic_write_text(a.out, report(res, weight, gains, zwidth_bounds(a.out.parent)))
    data = {"weight_N": weight, "mapped_gains": gains,
            "stiffnesses_N_per_m": list(runs.STIFFNESSES_N_PER_M),
            "schools": list(runs.SCHOOLS), "still_fraction": runs.STILL_FRACTION,
            "results": res}
    atomic_write_text(a.out.with_suffix(".json"), json.dumps(data, indent=1) + "\n")
    print(f"wrote {a.out} and {a.out.with_suffix('.json').name} "
          f"({len(res)} runs, {time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
