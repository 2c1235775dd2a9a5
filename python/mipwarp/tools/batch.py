"""mipwarp-batch: one homography, or one per file from a JSON or CSV list,
applied to many images in parallel, with a progress bar.

Jobs that read the same source share one Mipmap: the pyramid is built (or read
from a .tx) once per source and warped for each of its outputs. A failing job
is reported and the others go on; the exit code is 1 if any failed, and the
last line names the failed inputs. Without ``--scheduler`` the jobs run in a
local process pool; with it, on a Dask distributed cluster (the workers need
mipwarp and OpenImageIO installed and the files on a shared path).

A job list is a JSON array of objects, or a CSV file with a header row, with
the fields ``input``, ``output`` (optional: OUTDIR/<input's name>),
``homography`` (9 numbers row by row, source to destination pixels; in CSV as
columns h00..h22 or one ``homography`` column of 9 space-separated numbers) and
``size`` (optional "WxH"; default --size, else the input's size).

Nothing is lost: every check runs before any work, and all that fail are
reported at once. Two jobs that would write one file (as ``a/x.png`` and
``b/x.png`` into one --outdir do) are refused, naming both inputs; an output
that is an input is refused, always; an output that exists is refused without
--overwrite or --resume. An output that exists is complete: outputs are written
to a temporary, flushed and renamed, and the temporaries a killed run left are
removed. So after a crash or a Ctrl-C, the same command with --resume runs
the jobs whose outputs are missing and skips the rest.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import sys

import numpy as np

from . import _common as c
from . import need
from ._dask import DaskRun, connect
from ._io import ToolError, ToolErrors, check_writable, remove_stale_temporaries
from ._jobs import Group, Job, Options, run_group, run_jobs  # noqa: F401 (run_group: the tasks' function)
from ._pool import LocalPool
from ._report import Report

need("tqdm")

#: Seconds a local worker may go without finishing a job before it is killed (--timeout's default): ten
#: times the longest job measured (a 16k x 16k float source, read and warped once) on one slow core.
TIMEOUT = 600

#: At most this many of the checks' errors are listed; the count of the rest follows.
MAX_ERRORS = 10


def _homography(record: dict, where: str) -> list[float]:
    if all(f"h{r}{k}" in record for r in range(3) for k in range(3)):
        text = ",".join(str(record[f"h{r}{k}"]) for r in range(3) for k in range(3))
    elif "homography" in record:
        h = record["homography"]
        text = ",".join(str(v) for v in np.ravel(h)) if not isinstance(h, str) else ",".join(h.split())
    else:
        raise ToolError(f"{where}: no homography (give 'homography' or h00..h22)")
    values = c.numbers(text, f"homography of {where}")
    if len(values) != 9:
        raise ToolError(f"{where}: the homography needs 9 numbers, got {len(values)}")
    return values


def read_list(path: str) -> list[dict]:
    """The records of a JSON or CSV job list."""
    try:
        with open(path, newline="") as f:
            if path.lower().endswith(".csv"):
                return list(csv.DictReader(f))
            records = json.load(f)
    except OSError as e:
        raise ToolError(f"cannot read the job list '{path}': {e.strerror}") from None
    except ValueError as e:
        raise ToolError(f"cannot read the job list '{path}': {e}") from None
    if not isinstance(records, list) or not all(isinstance(r, dict) for r in records):
        raise ToolError(f"the job list '{path}' must be a JSON array of objects")
    return records


class _Checks:
    """Collects the errors of one pass of checks, to report them all at once."""

    def __init__(self):
        self.errors: list[str] = []

    def __call__(self, check, *args):
        """check(*args), or None with its ToolError collected."""
        try:
            return check(*args)
        except ToolError as e:
            self.errors.append(str(e))
            return None

    def raise_any(self) -> None:
        if self.errors:
            shown = self.errors[:MAX_ERRORS]
            if len(self.errors) > MAX_ERRORS:
                shown.append(f"and {len(self.errors) - MAX_ERRORS} more errors")
            raise ToolErrors(shown)


def check_outputs(groups: list[Group], overwrite: bool, resume: bool, checks: _Checks) -> None:
    """Collects an error unless every job writes a file of its own that is no
    input, into a folder that takes it, and that does not exist yet (unless
    `overwrite` or `resume`)."""
    inputs = {os.path.realpath(g.input) for g in groups}
    writers: dict[str, str] = {}
    folders: set[tuple[str, str]] = set()
    for g in groups:
        for job in g.jobs:
            target = os.path.realpath(job.output)
            if target in writers:
                checks.errors.append(f"'{writers[target]}' and '{g.input}' would both be written to '{job.output}': "
                                     "give the jobs outputs of their own (a --list with 'output')")
            writers[target] = g.input
            if target in inputs:
                checks.errors.append(f"the output '{job.output}' is an input: mipwarp-batch never overwrites its "
                                     "inputs")
            where = (os.path.dirname(job.output) or ".", os.path.splitext(job.output)[1].lower())
            if where not in folders:  # one check per folder and format: the same answer for all its files
                folders.add(where)
                checks(check_writable, job.output)
    existing = [job.output for g in groups for job in g.jobs if os.path.lexists(job.output)]
    if existing and not overwrite and not resume:
        more = f" (and {len(existing) - 1} more)" if len(existing) > 1 else ""
        checks.errors.append(f"the output '{existing[0]}'{more} exists: give --overwrite to replace it, or --resume "
                             "to keep it and run the jobs whose outputs are missing")


def _check_options(a, checks: _Checks) -> None:
    if a.jobs is not None and a.jobs < 1:
        checks.errors.append(f"--jobs {a.jobs}: give at least 1 worker process")
    if a.timeout is not None and not a.timeout >= 0:
        checks.errors.append(f"--timeout {a.timeout:g}: give seconds, or 0 for no timeout")
    if a.overwrite and a.resume:
        checks.errors.append("--overwrite and --resume contradict: --overwrite redoes every job, --resume keeps "
                             "the outputs that exist")
    if a.outdir is not None and not os.path.isdir(a.outdir):
        try:  # made, as the help's example expects: its parent must exist
            os.mkdir(a.outdir)
        except OSError as e:
            checks.errors.append(f"cannot make the output folder '{a.outdir}': {e.strerror}")
    if a.log is not None:
        folder = os.path.dirname(a.log) or "."
        if not os.path.isdir(folder) or not os.access(folder, os.W_OK) or os.path.isdir(a.log):
            checks.errors.append(f"cannot write the log '{a.log}': its folder '{folder}' does not exist or is not "
                                 "writable")


def _records(a, checks: _Checks) -> list[dict]:
    if a.list:
        if a.inputs or a.homography:
            checks.errors.append("give --list, or images with --homography, not both")
        records = checks(read_list, a.list) or []
        if not records and not checks.errors:
            checks.errors.append(f"the job list '{a.list}' holds no jobs")
        return records
    if a.homography is None:
        checks.errors.append("give --homography or --list (see --help)")
    if not a.inputs:
        checks.errors.append("no input images: give them before --homography, or a --list (see --help)")
    return [{"input": name, "homography": (a.homography or "").replace(",", " ")} for name in a.inputs]


def plan(args) -> list[Group]:
    """The groups of jobs, one per source, in the order the sources first
    appear, after every check of the command line and the job list: a
    ToolErrors lists each one that failed."""
    checks = _Checks()
    _check_options(args, checks)
    default_size = checks(c.parse_size, args.size) or (0, 0) if args.size else (0, 0)
    checks(c.border_value, args.border_value)
    groups: dict[str, Group] = {}
    for i, record in enumerate(_records(args, checks)):
        source = str(record.get("input") or "")
        where = f"job {i + 1}" + (f" ({source})" if source else "")
        if not source:
            checks.errors.append(f"{where}: no input")
        if not record.get("output") and not args.outdir:
            checks.errors.append(f"{where}: no output: give the job an 'output'" if args.list else
                                 f"{where}: no output: give --outdir, the folder of the outputs")
        output = str(record.get("output") or os.path.join(args.outdir or "", os.path.basename(source)))
        size = checks(c.parse_size, str(record["size"])) if record.get("size") else default_size
        homography = checks(_homography, record, where)
        if source and homography is not None and size is not None:
            groups.setdefault(source, Group(source)).jobs.append(Job(output, homography, size))
    if not checks.errors:  # outputs only of a list that parsed: else they add noise to the real errors
        check_outputs(list(groups.values()), args.overwrite, args.resume, checks)
    checks.raise_any()
    return list(groups.values())


def parser() -> c.Parser:
    p = c.Parser(prog="mipwarp-batch", description=__doc__.split("\n\n")[0].replace("\n", " "),
                 example="photos/*.jpg --homography 0.5,0.1,2,-0.05,0.6,1,0.001,0.002,1 --outdir out --size 640x480",
                 epilog="Job lists: " + " ".join(__doc__.split("\n\n")[2].split()) +
                        "\n\nAfter a failure: " + " ".join(__doc__.split("\n\n")[3].split()))
    p.add_argument("inputs", nargs="*", metavar="INPUT", help="images to warp with --homography")
    p.add_argument("--homography", metavar="H",
                   help="h00,h01,...,h22: one homography (source to destination) for all")
    p.add_argument("--list", metavar="FILE", help="a JSON or CSV job list, one homography per job")
    p.add_argument("--outdir", metavar="DIR", help="folder of the outputs the list does not name (made if missing)")
    p.add_argument("--size", metavar="WxH", help="output size (default: each input's)")
    c.add_filter(p)
    c.add_border(p, "each input")
    c.add_common_tail(p, "each input")
    p.add_argument("--jobs", type=int, default=os.cpu_count(), metavar="N",
                   help="local worker processes; default %(default)s (the CPUs here)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on the Dask distributed cluster whose scheduler is at ADDRESS (tcp://host:8786)")
    p.add_argument("--timeout", type=float, default=TIMEOUT, metavar="S",
                   help="seconds a job may run (locally) or the cluster may go without finishing one (Dask) "
                        "before the job is counted lost; 0 for none; default %(default)s")
    p.add_argument("--overwrite", action="store_true", help="replace outputs that exist (never an input)")
    p.add_argument("--resume", action="store_true",
                   help="skip the jobs whose outputs exist (complete by construction) and run the rest")
    p.add_argument("--log", metavar="FILE",
                   help="write a JSON line per job (input, output, status, error, seconds) to FILE (with --resume: "
                        "added to it)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


class Stopped(Exception):
    """SIGINT or SIGTERM arrived: the run stops."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _stop(signum, frame):
    for s in (signal.SIGINT, signal.SIGTERM):  # once: the cleanup that follows is not interrupted
        signal.signal(s, signal.SIG_IGN)
    raise Stopped(signum)


def _run(a, runner, options: Options, groups: list[Group], report: Report) -> int:
    """Runs the groups on `runner`, a LocalPool or a DaskRun; the exit code."""
    handlers = {s: signal.signal(s, _stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with runner:
            try:
                for result in runner.results(options, groups):
                    report.add(result)
            except Stopped as stop:
                abandoned = runner.abandoned()
                raise stop
    except Stopped as stop:
        report.close()
        remove_stale_temporaries([out for _, out in report.jobs])  # the abandoned jobs' temporaries
        report.stopped(str(stop), abandoned)
        return 128 + stop.signum
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
    report.close()
    remove_stale_temporaries([out for _, out in report.jobs])  # a lost worker's temporaries
    return report.finish(a.resume)


def batch(argv: list[str] | None) -> int:
    a = parser().parse_args(argv)
    groups = plan(a)
    options = Options(a.filter, a.texels, a.border, c.border_value(a.border_value), c.DEPTHS[a.depth], a.max_pixels,
                      a.linear_light)
    timeout = a.timeout or None
    if not a.scheduler:
        return _start(a, LocalPool(run_jobs, a.jobs, timeout), options, groups)
    with connect(a.scheduler, a.quiet) as client:
        return _start(a, DaskRun(client, timeout), options, groups)


def _start(a, runner, options: Options, groups: list[Group]) -> int:
    """Removes what a killed run left, skips the jobs --resume keeps, runs the rest."""
    report = Report([(g.input, j.output) for g in groups for j in g.jobs], len(groups), a.log, a.quiet, a.resume)
    remove_stale_temporaries([out for _, out in report.jobs])
    if a.resume:
        for g in groups:
            for job in g.jobs:
                if os.path.lexists(job.output):
                    report.skip(g.input, job.output)
        groups = [Group(g.input, [j for j in g.jobs if not os.path.lexists(j.output)]) for g in groups]
        groups = [g for g in groups if g.jobs]
    return _run(a, runner, options, groups, report)


main = c.tool_main("mipwarp-batch", batch)


if __name__ == "__main__":
    sys.exit(main())
