"""Command line: ``workbench run | validate | plugins | quantities | ephemeris | import-nbody | export-nbody | tui``.

Data (full-output blocks, the one-line summary, tables) go to stdout, diagnostics to
stderr. Exit codes: 0 converged (or a single trajectory completed), 1 not converged or
failed, 2 bad input (the message names file, line, key and the valid choices; an output
path that cannot be written is found before the run), 3 the run ended but a results file
could not be written where asked (the message names the fallback file it went to),
130 interrupted by Ctrl-C, SIGTERM or SIGHUP (the best result so far is still written;
a second signal aborts at once, and never leaves a truncated file).
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
from pathlib import Path

# the quantity catalogue, the report formats and the runners load their plugins and
# numba kernels: imported where a command needs them, so `--help` starts at once
from . import __version__, plotcmd
from .errors import WorkbenchError
from .outfiles import check_writable, write_with_fallback
from .registry import KINDS, default_registry



class Stream:
    """Standard output or error for the commands. Plain text is written as it is; Rich
    loads only for what needs it (markup, tables, the live table, the terminal's width),
    so that ``validate`` and ``run --quiet`` do not pay for importing it. Markup is off
    unless asked for: case names, titles ("[level1]") and loader messages ("[kg s/m]")
    are text."""

    def __init__(self, stderr: bool = False):
        self._stderr = stderr
        self._console = None

    @property
    def console(self):
        if self._console is None:
            from rich.console import Console

            self._console = Console(stderr=self._stderr, highlight=False, soft_wrap=True, markup=False)
        return self._console

    def print(self, *objects, end: str = "\n", markup: bool = False, highlight: bool = False, **kwargs) -> None:
        if not markup and not highlight and not kwargs and all(isinstance(o, str) for o in objects):
            (sys.stderr if self._stderr else sys.stdout).write(" ".join(objects) + end)
            return
        self.console.print(*objects, end=end, markup=markup, highlight=highlight, **kwargs)

    def __getattr__(self, name):  # width, is_terminal, ...: the Rich console's
        return getattr(self.console, name)


out = Stream()
err = Stream(stderr=True)


def error(message) -> None:
    """The one error format of every command: ``error: file:line: key: message``."""
    err.print(f"error: {message}", markup=False)


def _load(path) -> list:
    """The cases of a case file, or of an NBODY deck imported in memory (a deck with items
    that do not convert is bad input: every item is in the message)."""
    from .case import load_case
    from .nbody_deck import is_deck

    if not is_deck(path):
        return [load_case(path)]
    from .nbody_deck import import_deck

    deck = import_deck(path)
    if deck.problems:
        raise WorkbenchError("the deck does not convert completely (`workbench import-nbody` writes what does):\n"
                             + "\n".join(deck.messages()))
    return [c.case for c in deck.cases]


def _numbered(path, k: int):
    """``path`` for the first of several outputs, ``stem-k.suffix`` for the k-th (k >= 2)."""
    if path is None or k == 1:
        return path
    p = Path(path)
    return str(p.with_name(f"{p.stem}-{k}{p.suffix}"))


def cmd_validate(args) -> int:
    """Check case files (every message ``file:line: key: message``); ``--reference`` prints
    the case reference generated from the schema (the installed plugins' sections too)."""
    if args.reference:
        from .case.schema import reference_markdown

        out.print(reference_markdown(), markup=False, highlight=False)
        if not args.cases:
            return 0
    if not args.cases:
        err.print("error: give case files to check (or --reference)", markup=False)
        return 2
    from .batch import expand

    files, missing = expand(args.cases)  # files, folders (searched for cases and decks), globs
    for spec, why in missing:
        error(f"{spec}: {why}")
    bad = len(missing)
    for path in files:
        try:
            cases = _load(path)
        except WorkbenchError as exc:
            error(exc)
            bad += 1
            continue
        for k, case in enumerate(cases, 1):
            extra = f", level 1: {len(case.level1.vary)} variables" if case.level1 else ""
            which = f" case {k}" if len(cases) > 1 else ""
            out.print(f"{path}{which}: ok ({case.mode}, {len(case.stages)} stage(s){extra})")
    return 2 if bad else 0


def cmd_import_nbody(args) -> int:
    """Deck -> case YAML on stdout or in ``-o CASE.yaml`` (CASE-2.yaml, ... for stacked cases);
    the items that do not convert go to stderr as ``DECK:line: VARIABLE: message`` and head
    the YAML as comments. Exit 2 if there are any."""
    from .nbody_deck import import_deck

    deck = import_deck(args.deck)
    for message in deck.messages():
        error(message)
    for k, imported in enumerate(deck.cases, 1):
        target = _numbered(args.output, k)
        if target is None:
            if len(deck.cases) > 1:
                out.print(f"--- # case {k}", markup=False)
            out.print(imported.yaml, end="", markup=False)
        else:
            Path(target).write_text(imported.yaml)
            err.print(f"wrote {target}", markup=False)
    return 2 if deck.problems or not deck.cases else 0


def cmd_export_nbody(args) -> int:
    """Case -> NBODY deck on stdout or in ``-o DECK.nml``; what the deck cannot express goes
    to stderr and heads the deck as comments (exit 2 if anything)."""
    from .case import load_case
    from .nbody_deck import export_case

    deck = export_case(load_case(args.case))
    for message in deck.messages(args.case):
        err.print(f"not expressed: {message}", markup=False)
    if args.output:
        Path(args.output).write_text(deck.text)
        err.print(f"wrote {args.output}", markup=False)
    else:
        out.print(deck.text, end="", markup=False)
    return 2 if deck.notes else 0


def cmd_plugins(args) -> int:
    from rich.markup import escape

    from .case.schema import Section

    reg = default_registry()
    for kind, text in KINDS.items():
        out.print(f"[bold]{escape(kind)}[/bold]: {escape(text)}", markup=True)
        for name in reg.names(kind):
            try:
                cls = reg.get(kind, name)
            except WorkbenchError as exc:
                out.print(f"  {escape(name)}: [red]broken[/red] ({escape(str(exc))})", markup=True)
                continue
            decls = cls if isinstance(cls, (tuple, list)) else (cls if isinstance(cls, Section) else
                                                                getattr(cls, "section", None),)
            decls = [d for d in decls if isinstance(d, Section)]
            description = getattr(cls, "description", "") if not isinstance(cls, (tuple, list, Section)) else \
                "; ".join(d.title for d in decls)
            out.print(f"  {name}: {description}", markup=False)
            for d in decls:
                out.print(f"      case section {d.path}: {', '.join(d.names())}", markup=False)
                if args.describe:
                    for k in d.keys:
                        out.print(f"        {k.name} ({k.type}{', ' + k.unit if k.unit else ''}): {k.describe()}",
                                  markup=False)
            if args.describe and not isinstance(cls, (tuple, list, Section)):
                for opt in getattr(cls, "options", ()):
                    out.print(f"      {opt.describe()}")
                doc = (cls.__doc__ or "").strip()
                if doc:
                    for line in doc.splitlines():
                        out.print(f"      | {line.strip()}")
    return 0


def cmd_quantities(args) -> int:
    """The catalogue as a table: names, kinds and units whole (never cut), the NBODY
    location and the description wrapped to the terminal's width."""
    from rich.table import Table
    from rich.text import Text

    from . import quantities as Q

    shown = [q for q in Q.all_quantities() if not args.kind or q.kind == args.kind]
    table = Table(title="quantities", show_lines=False, box=None, pad_edge=False, collapse_padding=True)
    for col, key in (("name", "name"), ("kind", "kind"), ("unit", "unit")):
        table.add_column(col, no_wrap=True, min_width=max([len(col), *(len(getattr(q, key)) for q in shown)]))
    table.add_column("NBODY", overflow="fold", ratio=1)
    table.add_column("description", overflow="fold", ratio=3)
    for q in shown:
        table.add_row(*map(Text, (q.name, q.kind, q.unit, q.nbody, q.description)))  # "stage[1]" is no markup
    out.print(table)
    al = Q.aliases()
    if al:
        out.print("aliases: " + ", ".join(f"{a} = {n}" for a, n in sorted(al.items())))
    out.print("stage quantities exist for every stage: stage[2].isp, stage[3].duration, ...")
    return 0


def cmd_ephemeris(args) -> int:
    """Position and velocity of a body about another at an epoch (SI), from an ephemeris plugin."""
    import json

    from . import epochs

    registry = default_registry()
    try:
        if args.epoch.upper().startswith("JD"):
            t = epochs.from_julian(float(args.epoch[2:]), 0.0, args.scale or "TDB")
        else:
            t = epochs.parse(args.epoch, args.scale)
    except ValueError as exc:
        raise WorkbenchError(f"EPOCH: {exc} (or JD2461000.5 for a Julian date)") from None
    eph = registry.get("ephemerides", args.source)(frame=args.frame)
    s = eph.state(args.body, args.center, t)
    data = {"body": args.body, "center": args.center, "source": args.source, "frame": args.frame,
            "epoch": {"tdb": epochs.iso(t, "TDB"), "utc": epochs.iso(t, "UTC"), "tdb_seconds_past_j2000": t,
                      "julian_date_tdb": epochs.julian_date(t)},
            "position_m": [float(x) for x in s[:3]], "velocity_m_s": [float(x) for x in s[3:]],
            "distance_m": float(math.sqrt(sum(x * x for x in s[:3]))),
            "speed_m_s": float(math.sqrt(sum(x * x for x in s[3:])))}
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    out.print(f"{args.body} about {args.center} ({args.source}, {args.frame}) at {data['epoch']['tdb']} "
              f"= {data['epoch']['utc']} (JD {data['epoch']['julian_date_tdb']:.6f} TDB)")
    for label, vec, unit in (("R", s[:3], "m"), ("V", s[3:], "m/s")):
        out.print(f"  {label} = [{vec[0]: .9e}, {vec[1]: .9e}, {vec[2]: .9e}] {unit}")
    out.print(f"  r = {data['distance_m']:.9e} m   v = {data['speed_m_s']:.6f} m/s")
    return 0


def _summary_table(first, width: int):
    """The live one-line-summary table: headers wrapped at spaces (``name`` over
    ``[unit]``), every column at least as wide as the first record's cell, numbers never
    wrapped; a later, wider number that does not fit is cut with an ellipsis (marked).
    None when even the first record does not fit ``width`` columns: the records are then
    printed as plain lines, which the terminal wraps, so no number is cut."""
    from rich.table import Table
    from rich.text import Text

    from . import report

    headers = [_header_lines(h) for h in report.summary_header(first)]
    widths = [max(max(map(len, h.splitlines())), len(c)) for h, c in zip(headers, report.summary_row(first))]
    if sum(widths) + len(widths) - 1 > width:  # one blank between columns
        return None
    t = Table(title="one-line summary", box=None, pad_edge=False, padding=(0, 1), collapse_padding=True)
    for h, w in zip(headers, widths):
        t.add_column(Text(h), justify="right", min_width=w, no_wrap=True, overflow="ellipsis")  # not markup
    return t


def _header_lines(h: str) -> str:
    """``costate.lambda_v.x [kg s/m]`` as ``costate.`` / ``lambda_v.x`` / ``[kg s/m]``."""
    name, _, unit = h.partition(" [")
    head, dot, rest = name.partition(".")
    lines = [head + dot, rest] if dot and len(name) > 10 else [name]
    return "\n".join(lines + ([f"[{unit}"] if unit else []))


# signals that stop a run as Ctrl-C does: a terminal closed (SIGHUP), a batch system's or
# a container's stop (SIGTERM)
STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))
EXIT_NOT_WRITTEN = 3  # the run ended, but a results file went to the fallback (or to stdout)


class _StopRequest:
    """The first stop signal asks the run to stop after the current trajectory (everything
    solved is kept and written); a second one aborts at once (KeyboardInterrupt). Output
    files are written atomically, so an abort never leaves a truncated one."""

    def __init__(self):
        self.flag = False
        self._old = {}

    def __call__(self, signum, frame):
        if self.flag:
            raise KeyboardInterrupt
        self.flag = True
        name = signal.Signals(signum).name
        text = f"{'interrupt' if name == 'SIGINT' else name}: stopping after the current trajectory (again to abort)\n"
        try:  # os.write, not print: a handler that prints while the program prints raises "reentrant call"
            os.write(sys.stderr.fileno(), text.encode())
        except (OSError, ValueError, AttributeError):  # no real stderr (tests capture it): through Python
            try:
                sys.stderr.write(text)
            except (OSError, ValueError, RuntimeError):
                pass  # the terminal is gone (SIGHUP): the stop request still counts

    def __enter__(self):
        for sig in STOP_SIGNALS:
            self._old[sig] = signal.signal(sig, self)
        return self

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)
        return False


def _outputs(json_path, csv_path, result) -> list[tuple[str, str, object]]:
    """(option, path, text function) of each output file asked for."""
    out = []
    if json_path:
        out.append(("--json", json_path, result.json_text if result else None))
    if csv_path:
        out.append(("--csv", csv_path, result.csv_text if result else None))
    return out


def _write_outputs(json_path, csv_path, result) -> tuple[list[str], bool]:
    """Write the output files: (messages for stderr, all written where asked)."""
    notes, ok = [], True
    for option, path, text_of in _outputs(json_path, csv_path, result):
        text = text_of()
        where, reason = write_with_fallback(path, text)
        if where is None:
            ok = False
            notes.append(f"error: cannot write {path} ({reason}), nor a fallback file; "
                         f"the {option[2:].upper()} follows on standard output")
            sys.stdout.write(text)
            sys.stdout.flush()
        elif reason:
            ok = False
            notes.append(f"error: cannot write {path} ({reason}); written to {where} instead")
        else:
            notes.append(f"{'results' if option == '--json' else 'points table'} written to {path}")
    return notes, ok


def _write_plots(case, result, folder) -> list[str]:
    """``--plots DIR``: the figures, or why not (the results are written already)."""
    try:
        paths = plotcmd.write_result_plots(case, result, folder)
    except (WorkbenchError, OSError) as exc:
        return [f"error: --plots {exc}"]
    return [f"plots written to {folder}: " + ", ".join(p.name for p in paths)]


def cmd_run(args) -> int:
    from .batch import is_batch

    if args.jobs < 1:
        err.print(f"error: --jobs: expected a whole number >= 1, got {args.jobs}", markup=False)
        return 2
    if is_batch(args.cases, args.jobs):  # several cases, folders or globs: workbench/batch.py
        return _run_batch(args)
    args.case = args.cases[0]
    try:
        cases = _load(args.case)
    except WorkbenchError as exc:
        error(exc)
        return 2
    if args.scheduler:  # one case: a grid's points go to the cluster (a batch sends whole cases)
        from .batch import on_scheduler

        cases = [on_scheduler(c, args.scheduler, err) for c in cases]
    code = 0
    for k, case in enumerate(cases, 1):  # stacked cases of a deck run in turn, as in NBODY
        code = max(code, _run_case(case, args, _numbered(args.json, k), _numbered(args.csv, k)))
        if code == 130:
            break
    return code


def _run_batch(args) -> int:
    from .batch import run_batch

    if args.json or args.csv:
        err.print("error: --json and --csv are for one case; a batch writes --out-dir DIR (one JSON per case) "
                  "and/or --jsonl FILE", markup=False)
        return 2
    with _StopRequest() as stop:
        return run_batch(args.cases, jobs=args.jobs, scheduler=args.scheduler, out_dir=args.out_dir,
                         jsonl=args.jsonl, load=_load, out=out, err=err, stop=stop)


def _run_case(case, args, json_path, csv_path) -> int:
    from . import report, result_report
    from .runners import run

    for option, path, _ in _outputs(json_path, csv_path, None):  # before the run, not after it
        try:
            check_writable(path)
        except WorkbenchError as exc:
            error(f"{option} {exc}")
            return 2
    stop = _StopRequest()
    err.print(result_report.title(case))
    table = None
    live = None

    from .runners.result import RunRecord, SweepPoint

    points_mode = case.mode in ("level2", "sweep")  # plain lines, interrupted by YIELDS lines

    def observer(rec):
        nonlocal table, live
        if args.quiet:
            return
        if not isinstance(rec, RunRecord):  # a solution of level 2 or a sweep, or a note
            out.print(report.yields_line(rec) if isinstance(rec, SweepPoint) else rec.text, markup=False)
            return
        if table is None:
            table = _summary_table(rec, out.width) if out.is_terminal and not points_mode else None
            if table is not None:
                from rich.live import Live

                live = Live(table, console=out, refresh_per_second=8, transient=False)
                live.start()
            else:
                table = False
                out.print("  ".join(report.summary_header(rec)), markup=False)
        if live is not None:
            from rich.text import Text

            table.add_row(*map(Text, report.summary_row(rec)))
        else:
            out.print("  ".join(report.summary_row(rec)))

    with stop:
        try:
            result = run(case, observer=observer, should_stop=lambda: stop.flag)
        except WorkbenchError as exc:
            error(exc)
            return 2
        finally:
            if live is not None:
                live.stop()
        if stop.flag and result.status not in ("converged", "completed"):
            result.status = "cancelled"
        # the files first: a report that cannot be printed (a closed pipe) loses nothing
        notes, written = _write_outputs(json_path, csv_path, result)
        if getattr(args, "plots", None):
            notes += _write_plots(case, result, args.plots)
        _print_result(args, case, result)
        for note in notes:
            err.print(note)
    if not written:
        return EXIT_NOT_WRITTEN
    if result.status == "cancelled":
        return 130
    return 0 if result.converged else 1


def _print_result(args, case, result) -> None:
    from . import result_report

    if not args.quiet and args.full:
        for line in result_report.output_lines(case, result):
            out.print(line)
    out.print("")
    for line in result_report.summary_lines(result):
        out.print(line)


def cmd_tui(args) -> int:
    try:
        from .tui.app import main as tui_main
    except ImportError as exc:
        error(f"the terminal UI is not available ({exc})")
        return 2
    return tui_main(args.paths)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="workbench", description="Trajectory workbench (NBODY, MAESTRO)")
    ap.add_argument("--version", action="version", version=f"workbench {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="run cases or NBODY decks (level 1 if it has one, else one trajectory); "
                       "several cases, folders or globs run as a batch")
    p.add_argument("cases", nargs="+", metavar="CASE",
                   help="a case file (.yaml) or an NBODY deck (.nml, .deck, or &NAME groups); several, folders "
                   "or glob patterns: a batch (one line per case and a summary table)")
    p.add_argument("--json", metavar="FILE", help="write the results contract (JSON) of one case")
    p.add_argument("--csv", metavar="FILE", help="write the points of a sweep, grid or level 2 (CSV) of one case")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="batch: run N cases at a time (processes)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (tcp://HOST:PORT): a batch's cases, "
                   "or the points of one grid case, run on its cluster")
    p.add_argument("--out-dir", default="results", metavar="DIR",
                   help="batch: one JSON results file per case in DIR (default results/)")
    p.add_argument("--jsonl", metavar="FILE", help="batch: the results of every case as JSON lines in FILE")
    p.add_argument("--quiet", action="store_true", help="only the closing summary")
    p.add_argument("--no-full", dest="full", action="store_false",
                   help="skip the full-output blocks of the first and converged trajectories")
    p.add_argument("--plots", metavar="DIR", help="write the figures (PNG, matplotlib) into DIR, as `workbench plot`")
    p.set_defaults(fn=cmd_run)
    p = sub.add_parser("validate", help="check case files and NBODY decks")
    p.add_argument("cases", nargs="*", metavar="CASE",
                   help="a case file or NBODY deck; folders (searched for both) and glob patterns too")
    p.add_argument("--reference", action="store_true",
                   help="print the case reference (Markdown) generated from the installed sections")
    p.set_defaults(fn=cmd_validate)
    p = sub.add_parser("plugins", help="list installed plugins")
    p.add_argument("--describe", action="store_true", help="with options and documentation")
    p.set_defaults(fn=cmd_plugins)
    p = sub.add_parser("quantities", help="list the quantity catalogue")
    p.add_argument("--kind", choices=("input", "state", "vehicle"))
    p.set_defaults(fn=cmd_quantities)
    p = sub.add_parser("ephemeris", help="position and velocity of a body at an epoch (SI)")
    p.add_argument("body", help="sun, mercury, ..., earth, earth-moon, moon, mars, ..., pluto")
    p.add_argument("epoch", help="an ISO date (2030-07-01T12:00:00, optionally ending in TDB, TT or UTC) "
                   "or JD<julian date>")
    p.add_argument("--center", default="sun", help="the body the state is about (default sun)")
    p.add_argument("--source", default="jpl-de", help="ephemeris plugin: jpl-de (DE421) or nbody-table1")
    p.add_argument("--frame", default="ecliptic", choices=("icrf", "ecliptic", "of-date"),
                   help="ICRF, the ecliptic of J2000 (default), or NBODY's mean ecliptic and equinox of date")
    p.add_argument("--scale", choices=("TDB", "TT", "UTC"), help="time scale of EPOCH (default TDB)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(fn=cmd_ephemeris)
    p = sub.add_parser("import-nbody", help="convert an NBODY input deck (NAMELIST) to case YAML")
    p.add_argument("deck")
    p.add_argument("-o", "--output", metavar="CASE.yaml", help="write here (stacked cases: CASE-2.yaml, ...); "
                   "default stdout")
    p.set_defaults(fn=cmd_import_nbody)
    p = sub.add_parser("export-nbody", help="write an NBODY input deck for a case")
    p.add_argument("case")
    p.add_argument("-o", "--output", metavar="DECK.nml", help="write here; default stdout")
    p.set_defaults(fn=cmd_export_nbody)
    plotcmd.add_parser(sub)
    p = sub.add_parser("tui", help="open the terminal UI")
    p.add_argument("paths", nargs="*", default=[str(Path("cases"))])
    p.set_defaults(fn=cmd_tui)
    args = ap.parse_args(argv)
    try:
        return args.fn(args)
    except KeyboardInterrupt:
        err.print("aborted")
        return 130
    except WorkbenchError as exc:
        error(exc)
        return 2


if __name__ == "__main__":
    sys.exit(main())
