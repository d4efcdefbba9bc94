"""The ``legsim`` command line.

Exit codes: 0 success; 2 bad input (one line on stderr, no traceback unless
``--debug``); 3 the simulation diverged (outputs kept up to that time); 130
interrupted (outputs kept, marked interrupted); 4 ``snapshot`` only: the Rerun
viewer could not start, did not load the recording in time, or a view reported
an error (one line saying what to do).
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
import traceback
from collections.abc import Sequence
from pathlib import Path

from legsim.config import ConfigError, list_scenarios, load_scenario, parse_assignment
from legsim.params import ParameterError

EXIT_USAGE = 2


class UsageError(Exception):
    """Bad input from the user: printed as one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, no usage dump
        raise UsageError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="legsim", description="Hydraulic drive unit (HDU) and leg simulation "
                "in MuJoCo, with the paper's impedance control; recordings for Rerun.")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    sub.add_parser("list", help="list the scenarios with their descriptions")
    r = sub.add_parser("run", help="run a scenario and save its outputs")
    r.add_argument("scenario", help="a name in scenarios/ or a path to a TOML file")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a configuration key (SI units), e.g. sim.duration=0.5")
    r.add_argument("--out", type=Path, default=None,
                   help="output directory (default runs/<scenario>-<time>)")
    r.add_argument("--no-rrd", action="store_true", help="do not write recording.rrd")
    r.add_argument("--quiet", action="store_true", help="print nothing but errors")
    for sp in (r,):
        sp.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="show tracebacks")
    _add_snapshot_parser(sub)
    k = sub.add_parser("keys", help="list every configuration key with unit and range")
    k.add_argument("prefix", nargs="?", default="", help="only keys starting with this")
    return p


# --- legsim snapshot (legsim/run_snapshot.py) -------------------------------------------------
EXIT_VIEWER = 4


def _add_snapshot_parser(sub) -> None:
    s = sub.add_parser("snapshot", help="pictures of a run in the real Rerun viewer, headless")
    s.add_argument("run_dir", type=Path, help="output directory of 'legsim run'")
    s.add_argument("--time", type=float, default=None, metavar="T",
                   help="time cursor [s] (default: the most telling moment: peak ground force, "
                        "load release, reference step + rise time, else mid-run)")
    s.add_argument("--out", type=Path, default=None, help="folder (default RUN_DIR/snapshots)")
    s.add_argument("--size", default="1600x900", metavar="WxH", help="viewer size [px]")
    s.add_argument("--timeout", type=float, default=60.0, metavar="S",
                   help="bound on the whole snapshot [s]")


def _cmd_snapshot(args: argparse.Namespace) -> int:
    from legsim.run_snapshot import RunDirError, snapshot_run
    from legsim.snapshot import SnapshotError

    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        raise UsageError(f"--size {args.size}: expected WxH, e.g. 1600x900") from None
    try:
        result, moment = snapshot_run(args.run_dir, args.time, args.out, (w, h), args.timeout)
    except RunDirError as e:
        raise UsageError(str(e)) from e
    except SnapshotError as e:
        print(f"legsim: snapshot failed: {e}", file=sys.stderr)
        return EXIT_VIEWER
    print(f"t = {moment.time_s:.4g} s ({moment.reason}), {len(result.view_pngs)} views, "
          f"{result.wall_time_s:.1f} s")
    print(f"viewer: {result.viewer_png}")
    for name, png in sorted(result.view_pngs.items()):
        print(f"  {name}: {png}")
    print(f"open interactively: rerun {args.run_dir / 'recording.rrd'}")
    return 0
# --- end legsim snapshot ------------------------------------------------------------------------


def _sigterm(signum, frame):  # noqa: ARG001
    raise KeyboardInterrupt


def _cmd_list() -> int:
    rows = list_scenarios()
    width = max((len(n) for n, _ in rows), default=0)
    for name, desc in rows:
        print(f"{name:<{width}}  {desc}")
    return 0


def _cmd_keys(prefix: str) -> int:
    from legsim.config import SCHEMA

    for k in SCHEMA.values():
        if not k.name.startswith(prefix):
            continue
        rng = ", ".join(k.choices) if k.choices else k.range_text()
        unit = f" [{k.unit}]" if k.unit not in ("", "-") else ""
        print(f"{k.name}{unit} = {k.default!r}: {k.doc} ({rng})")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from legsim.progress import ProgressBar
    from legsim.run import run

    overrides = dict(parse_assignment(a) for a in args.set)
    cfg = load_scenario(args.scenario, overrides)
    out = args.out
    if out is None:
        out = Path("runs") / f"{cfg.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a directory")
    bar = None if args.quiet else ProgressBar(cfg.name)
    if not args.quiet:
        print(f"{cfg.name}: simulating {cfg['sim.duration']:g} s into {out}/", flush=True)
    outcome = run(cfg, out, rrd=not args.no_rrd, progress=bar)
    m = outcome.metrics
    if outcome.result.status != "completed":
        print(f"legsim: {outcome.result.message}; outputs up to then in {out}", file=sys.stderr)
    if not args.quiet:
        print(f"{cfg.name}: {m['status']}, {m['sim_time_s']:.3g} s simulated in "
              f"{m['wall_time_s']:.3g} s ({m['real_time_factor']:.3g}x real time), "
              f"{m['steps']} physics steps")
        for key in ("rise_time_s", "overshoot", "steady_state_error_m",
                    "stiffness_static_N_per_m", "stiffness_dynamic_N_per_m",
                    "peak_ground_force_N", "stall_events"):
            if key in m and m[key] is not None:
                print(f"  {key} = {m[key]:.4g}")
        print(f"outputs: {out}/ (scenario.toml, signals.npz, metrics.json"
              f"{', recording.rrd' if not args.no_rrd else ''})")
        if not args.no_rrd:
            print(f"view: rerun {out / 'recording.rrd'}")
    return outcome.exit_code


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    signal.signal(signal.SIGTERM, _sigterm)
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    from legsim.coupling import ModelError
    from legsim.loads import LoadFileError

    try:
        args = _parser().parse_args(argv)
        if args.command == "list":
            return _cmd_list()
        if args.command == "keys":
            return _cmd_keys(args.prefix)
        if args.command == "run":
            return _cmd_run(args)
        if args.command == "snapshot":
            return _cmd_snapshot(args)
        _parser().print_help()
        return EXIT_USAGE
    except (UsageError, ConfigError, LoadFileError, ParameterError, ModelError) as e:
        if debug:
            traceback.print_exc()
        print(f"legsim: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("legsim: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
