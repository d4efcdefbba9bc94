"""Writes the quadruped's robot file from the leg model: ``python -m legsim.tools.quadruped_model``.

``--write`` replaces ``models/hydraulic_quadruped/hydraulic_quadruped.xml``
with what `legsim.rigs.quadruped.assembly.robot_xml` produces; without it
the command prints whether the committed file is up to date (exit 1 if not).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    """Command line entry; returns the exit status."""
    os.environ.setdefault("MUJOCO_GL", "disable")
    from legsim.outputs.files import atomic_write_text
    from legsim.rigs.quadruped.assembly import robot_xml
    from legsim.rigs.quadruped.model import robot_path

    ap = argparse.ArgumentParser(prog="python -m legsim.tools.quadruped_model",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="write the robot file")
    args = ap.parse_args(argv)
    text, path = robot_xml(), robot_path()
    if args.write:
        atomic_write_text(path, text)
        print(f"wrote {path}")
        return 0
    same = path.exists() and path.read_text() == text
    print(f"{path}: {'up to date' if same else 'STALE: run with --write'}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
