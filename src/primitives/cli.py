"""The ``primitives`` command: ``primitives list`` and ``primitives reproduce``."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="primitives",
        description="Robot control with motor primitives: reproduce the comparison of DMPs and "
                    "EDAs (Nah, Lachner and Hogan).")
    from ._version import __version__

    p.add_argument("--version", action="version", version=f"primitives {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.add_parser("list", help="list the paper's examples and their variants")
    r = sub.add_parser("reproduce", help="run examples; write data, figures and a summary")
    r.add_argument("names", nargs="*", metavar="NAME",
                   help="examples to run (all when none is named); NAME or NAME:VARIANT")
    r.add_argument("--out", default="results", type=Path, help="output folder (default: results)")
    r.add_argument("--no-figures", action="store_true", help="write data and summaries only")
    r.add_argument("--video", action="store_true",
                   help="also render a short MP4 per planar run (needs EGL or OSMesa)")
    r.add_argument("--quiet", action="store_true", help="print only the summary table")
    from .learn.cli import add_parser as _add_learn  # primitives learn NAME (issue 14)

    _add_learn(sub)
    return p


def _list() -> int:
    from .paper import EXAMPLES

    for ex in EXAMPLES.values():
        print(f"{ex.name}  —  {ex.title}")
        for v, d in zip(ex.variants, ex.descriptions):
            print(f"    {v:15s} {d}")
    return 0


def _selection(names: list[str]) -> list[tuple[str, list[str]]]:
    from .paper import EXAMPLES, example

    if not names:
        return [(n, list(e.variants)) for n, e in EXAMPLES.items()]
    chosen: dict[str, list[str]] = {}
    for item in names:
        name, _, variant = item.partition(":")
        ex = example(name)  # raises UnknownNameError listing the names
        if variant and variant not in ex.variants:
            from .errors import UnknownNameError

            raise UnknownNameError(f"variant of {name!r}", variant, ex.variants)
        chosen.setdefault(name, [])
        for v in [variant] if variant else ex.variants:
            if v not in chosen[name]:
                chosen[name].append(v)
    return list(chosen.items())


def _failed_row(name: str, variant: str, exc: BaseException) -> dict[str, Any]:
    return {"example": name, "variant": variant, "space": "", "duration": None,
            "max_tracking_error": None, "final_error": None, "time_to_goal": None,
            "peak_energy": None, "min_lambda": None,
            "stopped": f"failed: {type(exc).__name__}: {exc}"}


def _fmt(x: Any, unit: str = "") -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if isinstance(x, float):
        return f"{x:.4g}{unit}"
    return str(x)


#: What each column of the summary means (written under the table).
SUMMARY_KEY = """\
Key:
- *max tracking error*: the largest Euclidean distance, over the run, between what the robot
  did and the trajectory its controller was following: a DMP's desired trajectory (its
  rollout), an EDA's virtual trajectory. In joint space [rad] for joint-space runs, of the end
  effector [m] for task-space runs. For an EDA it includes the start when the robot starts off
  its virtual trajectory (discrete-rhythmic, eda-task).
- *final error*: distance of the last sample from the movement's final goal (– for the
  rhythmic runs, which have none).
- *time to goal*: first time within 1 cm (or 0.01 rad) of the final goal.
- *peak energy*: largest L_c = T + lambda U of an energy-limited impedance [J].
- *min lambda*: smallest impedance scale lambda of an energy-limited impedance.
- *stopped*: why a run ended early (by design for the exact DMP at the singularity).
- *run at*: when the row was computed; rows of earlier runs kept by a partial rerun show
  their own time.
"""


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    """The summary table as Markdown."""
    head = ("| example | variant | max tracking error | final error | time to goal (1 cm) "
            "| peak energy | min lambda | stopped | run at |\n"
            "|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for r in rows:
        unit = " rad" if r["space"] == "joint" else " m"
        stopped = r["stopped"] or ""
        if stopped.startswith("failed"):
            stopped = "FAILED:"
        lines.append(
            f"| {r['example']} | {r['variant']} | {_fmt(r['max_tracking_error'], unit)} "
            f"| {_fmt(r['final_error'], unit)} | {_fmt(r['time_to_goal'], ' s')} "
            f"| {_fmt(r['peak_energy'], ' J')} | {_fmt(r['min_lambda'])} "
            f"| {stopped.split(':')[0] if stopped else 'no'} | {r.get('run_at', '–')} |")
    return head + "\n".join(lines) + "\n"


def _merged(out: Path, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows of an earlier summary in ``out`` that this run did not redo, plus ``rows``.

    Ordered as ``primitives list`` orders the examples and their variants.
    """
    from .paper import EXAMPLES

    old: list[dict[str, Any]] = []
    try:
        old = list(json.loads((out / "summary.json").read_text())["runs"])
    except (OSError, ValueError, KeyError, TypeError):
        old = []  # no earlier summary, or not one of ours: start afresh
    fresh = {(r["example"], r["variant"]) for r in rows}
    kept = [r for r in old if isinstance(r, dict) and (r.get("example"), r.get("variant"))
            not in fresh and r.get("example") in EXAMPLES
            and r.get("variant") in EXAMPLES[r["example"]].variants]

    def order(r: dict[str, Any]) -> tuple[int, int]:
        names = list(EXAMPLES)
        ex = EXAMPLES[r["example"]]
        return names.index(r["example"]), list(ex.variants).index(r["variant"])

    return sorted(kept + rows, key=order)


def _now() -> str:
    return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime())


def _write_summary(out: Path, rows: list[dict[str, Any]], interrupted: bool) -> None:
    from ._io import atomic_write_text

    rows = _merged(out, rows)
    doc = {"runs": rows, "complete": not interrupted}
    atomic_write_text(out / "summary.json", json.dumps(doc, indent=2))
    md = "# primitives reproduce: summary\n\n" + summary_markdown(rows)
    if interrupted:
        md += "\nInterrupted: only the runs above finished.\n"
    md += "\n" + SUMMARY_KEY
    atomic_write_text(out / "summary.md", md)


def _unwritable(out: Path) -> str | None:
    """Why results cannot be written to the folder ``out`` (created if need be), or None."""
    if out.exists() and not out.is_dir():
        return "is an existing file; name a folder (it is created if it does not exist)"
    try:
        out.mkdir(parents=True, exist_ok=True)
        import tempfile

        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        return f"cannot write there ({exc.strerror or exc})"
    return None


def _reproduce(args: argparse.Namespace) -> int:
    from . import paper
    from ._io import atomic_savez
    from .errors import UnknownNameError

    try:
        selection = _selection(args.names)
    except UnknownNameError as exc:
        print(f"primitives: {exc}", file=sys.stderr)
        return 2
    out: Path = args.out
    problem = _unwritable(out)
    if problem:
        print(f"primitives: --out {out}: {problem}", file=sys.stderr)
        return 2
    rows: list[dict[str, Any]] = []
    interrupted = False
    failures = 0
    started = time.perf_counter()
    try:
        for name, variants in selection:
            folder = out / name
            folder.mkdir(exist_ok=True)
            runs = []
            for variant in variants:
                t0 = time.perf_counter()
                try:
                    result = paper.run(name, variant)
                except Exception as exc:  # a broken run is reported; the others still run
                    failures += 1
                    rows.append(_failed_row(name, variant, exc) | {"run_at": _now()})
                    # an earlier run's data must not look like this run's result
                    (folder / f"{variant}.npz").unlink(missing_ok=True)
                    print(f"{name:20s} {variant:15s} FAILED: {type(exc).__name__}: {exc}",
                          file=sys.stderr, flush=True)
                    continue
                atomic_savez(folder / f"{variant}.npz", "primitives.PaperRun", 1, result.arrays(),
                             {"example": name, "variant": variant,
                              "stopped": result.record.stopped})
                runs.append(result)
                rows.append(result.metrics() | {"run_at": _now()})
                if not args.quiet:
                    note = f"  (stopped: {result.record.stopped})" if result.record.stopped else ""
                    print(f"{name:20s} {variant:15s} {time.perf_counter() - t0:6.2f} s{note}",
                          flush=True)
            if args.no_figures or not runs:  # an earlier figure would show other data
                (folder / "figure.png").unlink(missing_ok=True)
            if not args.no_figures and runs:
                from .plotting import save_figure

                save_figure(paper.example_figure(paper.example(name), runs),
                            folder / "figure.png")
                if args.video:
                    from .plotting import render_videos

                    for msg in render_videos(runs, folder):
                        print(msg)
    except KeyboardInterrupt:
        interrupted = True
        print("\ninterrupted: keeping the runs that finished", file=sys.stderr)
    except OSError as exc:  # the folder became unwritable, the disk is full: one line, not a trace
        print(f"primitives: --out {out}: {exc}", file=sys.stderr)
        return 1
    try:
        _write_summary(out, rows, interrupted)
    except OSError as exc:
        print(f"primitives: --out {out}: {exc}", file=sys.stderr)
        return 1
    print()
    print(summary_markdown(rows))
    print(f"{len(rows)} runs in {time.perf_counter() - started:.1f} s; results in {out}/")
    if failures:
        print(f"{failures} run(s) failed", file=sys.stderr)
    return 130 if interrupted else (1 if failures else 0)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``primitives`` console script."""
    args = _parser().parse_args(argv)
    if args.command == "list":
        return _list()
    if args.command == "reproduce":
        if args.video:  # MuJoCo picks its OpenGL backend when it is first imported
            from .plotting import select_offscreen_gl

            select_offscreen_gl()
        return _reproduce(args)
    if args.command == "learn":
        from .learn.cli import run as _learn

        return _learn(args)
    _parser().print_help()
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
