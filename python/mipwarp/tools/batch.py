"""mipwarp-batch: one homography, or one per file from a JSON or CSV list,
applied to many images in parallel, with a progress bar.

Jobs that read the same source share one Mipmap: the pyramid is built (or read
from a .tx) once per source and warped for each of its outputs. A failing job
is reported and the others go on; the exit code is 1 if any failed. Without
``--scheduler`` the jobs run in a local process pool; with it, on a Dask
distributed cluster (the workers need mipwarp and OpenImageIO installed and the
files on a shared path).

A job list is a JSON array of objects, or a CSV file with a header row, with
the fields ``input``, ``output`` (optional: OUTDIR/<input's name>),
``homography`` (9 numbers row by row, source to destination pixels; in CSV as
columns h00..h22 or one ``homography`` column of 9 space-separated numbers) and
``size`` (optional "WxH"; default --size, else the input's size).

Nothing is lost: before any work, two jobs that would write one file (as
``a/x.png`` and ``b/x.png`` into one --outdir do) are refused, naming both
inputs; an output that is an input is refused, always; an output that exists
is refused without --overwrite.
"""

from __future__ import annotations

import concurrent.futures
import csv
import json
import multiprocessing
import os
import sys
from dataclasses import dataclass, field

import numpy as np

from . import _common as c
from . import need
from ._io import ToolError, read_mipmap, write_image

tqdm = need("tqdm").tqdm


@dataclass
class Job:
    output: str
    homography: list[float]  # 9 numbers, row by row
    size: tuple[int, int]    # (0, 0): the input's size


@dataclass
class Options:
    filter: str = "gaussian"
    texels: int = 32
    border: str = "constant"
    value: tuple = (0.0, 0.0, 0.0, 0.0)
    depth: str | None = None


@dataclass
class Group:
    """The jobs of one source: its pyramid is made once for all of them."""
    input: str
    jobs: list[Job] = field(default_factory=list)


def run_group(group: Group, options: Options) -> list[tuple[str, str | None]]:
    """Runs the jobs of one source; returns (output, error message or None) for each.
    A top-level function, so that process pools and Dask can ship it."""
    try:
        pyramid, source, _, fmt = read_mipmap(group.input)
    except (ToolError, ValueError, OSError) as e:
        return [(job.output, f"{group.input}: {e}") for job in group.jobs]
    results = []
    for job in group.jobs:
        try:
            M = np.array(job.homography, dtype=np.float64).reshape(3, 3)
            size = job.size if job.size != (0, 0) else (source.shape[1], source.shape[0])
            result = c.warp(pyramid, source, M, size, options.filter, options.texels, options.border, options.value)
            write_image(job.output, result, options.depth or fmt)
            results.append((job.output, None))
        except (ToolError, ValueError, OSError) as e:
            results.append((job.output, " ".join(str(e).split())))
    return results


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


def check_outputs(groups: list[Group], overwrite: bool) -> None:
    """Raises unless every job writes a file of its own that is no input, and
    that does not exist yet unless `overwrite`."""
    inputs = {os.path.realpath(g.input) for g in groups}
    writers: dict[str, str] = {}
    for g in groups:
        for job in g.jobs:
            target = os.path.realpath(job.output)
            if target in writers:
                raise ToolError(f"'{writers[target]}' and '{g.input}' would both be written to '{job.output}': "
                                "give the jobs outputs of their own (a --list with 'output')")
            writers[target] = g.input
            if target in inputs:
                raise ToolError(f"the output '{job.output}' is an input: mipwarp-batch never overwrites its inputs")
    existing = [job.output for g in groups for job in g.jobs if os.path.lexists(job.output)]
    if existing and not overwrite:
        more = f" (and {len(existing) - 1} more)" if len(existing) > 1 else ""
        raise ToolError(f"the output '{existing[0]}'{more} exists: give --overwrite to replace it")


def plan(args) -> list[Group]:
    """The groups of jobs, one per source, in the order the sources first appear."""
    default_size = c.parse_size(args.size) if args.size else (0, 0)
    if args.list:
        records = read_list(args.list)
        if not records:
            raise ToolError(f"the job list '{args.list}' holds no jobs")
    else:
        if args.homography is None:
            raise ToolError("give --homography or --list (see --help)")
        if not args.inputs:
            raise ToolError("no input images: give them before --homography, or a --list (see --help)")
        records = [{"input": name, "homography": args.homography.replace(",", " ")} for name in args.inputs]
    groups: dict[str, Group] = {}
    for i, record in enumerate(records):
        where = f"job {i + 1}"
        if not record.get("input"):
            raise ToolError(f"{where}: no input")
        source = str(record["input"])
        if not record.get("output") and not args.outdir:
            raise ToolError(f"{where}: no output, and no --outdir")
        output = str(record.get("output") or os.path.join(args.outdir, os.path.basename(source)))
        size = c.parse_size(str(record["size"])) if record.get("size") else default_size
        groups.setdefault(source, Group(source)).jobs.append(Job(output, _homography(record, where), size))
    check_outputs(list(groups.values()), args.overwrite)
    return list(groups.values())


def parser() -> c.Parser:
    p = c.Parser(prog="mipwarp-batch", description=__doc__.split("\n\n")[0].replace("\n", " "),
                 example="photos/*.jpg --homography 0.5,0.1,2,-0.05,0.6,1,0.001,0.002,1 --outdir out --size 640x480",
                 epilog="Job lists: " + " ".join(__doc__.split("\n\n")[2].split()))
    p.add_argument("inputs", nargs="*", metavar="INPUT", help="images to warp with --homography")
    p.add_argument("--homography", metavar="H", help="h00,h01,...,h22: one homography (source to destination) for all")
    p.add_argument("--list", metavar="FILE", help="a JSON or CSV job list, one homography per job")
    p.add_argument("--outdir", metavar="DIR", help="folder of the outputs the list does not name")
    p.add_argument("--size", metavar="WxH", help="output size (default: each input's)")
    c.add_filter(p)
    c.add_border(p, "each input")
    c.add_common_tail(p, "each input")
    p.add_argument("--jobs", type=int, default=os.cpu_count(), metavar="N",
                   help="local worker processes; default %(default)s (the CPUs here)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on the Dask distributed cluster whose scheduler is at ADDRESS (tcp://host:8786)")
    p.add_argument("--overwrite", action="store_true", help="replace outputs that exist (never an input)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _local(groups, options, jobs):
    """(group, results) as each group finishes, from a local process pool.
    Workers are spawned, not forked: a fork of a process whose OpenCV or
    OpenImageIO threads hold a lock would deadlock."""
    spawn = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=spawn) as pool:
        futures = {pool.submit(run_group, g, options): g for g in groups}
        for future in concurrent.futures.as_completed(futures):
            yield futures[future], future.result()


#: Seconds to wait for the Dask scheduler to answer, and for a first worker.
CONNECT_TIMEOUT = 10


def _connect(address: str, quiet: bool):
    """A Client of the Dask scheduler at `address` whose workers can run the
    jobs, or a ToolError within about CONNECT_TIMEOUT seconds."""
    Client = need("distributed").Client

    if not quiet:
        print(f"mipwarp-batch: connecting to the Dask scheduler at {address} ...", file=sys.stderr, flush=True)
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as e:
        raise ToolError(f"cannot connect to the Dask scheduler at {address}: {e}") from None
    try:
        try:
            client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
        except TimeoutError:
            raise ToolError(f"the Dask scheduler at {address} has no workers (waited {CONNECT_TIMEOUT} s)") from None

        def missing():  # runs on each worker: a nested function travels by value, not by its module's name
            try:
                import mipwarp.tools.batch  # noqa: F401
            except ImportError as e:  # the package that is missing, not the module that needed it
                return e.name.partition(".")[0] if e.name else str(e)
            except SystemExit as e:  # need()'s MissingDependency, by a builtin name: nothing of mipwarp's travels
                return getattr(e, "package", str(e))
            return None

        lacking = {worker: name for worker, name in client.run(missing).items() if name}
        if lacking:
            workers = sorted(lacking)
            where = (f"the Dask worker {workers[0]}" if len(workers) == 1 else
                     f"{len(workers)} Dask workers ({', '.join(workers)})")
            raise ToolError(f"{where} of the scheduler at {address} cannot import "
                            f"{', '.join(sorted(set(lacking.values())))}: install mipwarp (with OpenImageIO) there")
    except BaseException:
        client.close()
        raise
    return client


def _dask(groups, options, client):
    """(group, results) as each group finishes, from a Dask distributed cluster."""
    from distributed import as_completed

    futures = {client.submit(run_group, g, options, pure=False): g for g in groups}
    for future in as_completed(futures):
        try:
            results = future.result()
        except Exception as e:  # a worker that joined after the check, or one that died
            raise ToolError(f"a Dask worker failed on '{futures[future].input}': {type(e).__name__}: "
                            f"{' '.join(str(e).split())}") from None
        yield futures[future], results


def _report(groups, finished, quiet: bool) -> int:
    """Counts the results as they come, reports the failures; the exit code."""
    failures = []
    with tqdm(total=sum(len(g.jobs) for g in groups), unit="image", disable=quiet, file=sys.stderr) as bar:
        for _, results in finished:
            failures += [(out, err) for out, err in results if err]
            bar.update(len(results))
    for out, err in failures:
        print(f"mipwarp-batch: failed: {out}: {err}", file=sys.stderr)
    done = sum(len(g.jobs) for g in groups) - len(failures)
    print(f"{done} written, {len(failures)} failed, from {len(groups)} sources")
    return 1 if failures else 0


def batch(argv: list[str] | None) -> int:
    a = parser().parse_args(argv)
    if a.outdir and not os.path.isdir(a.outdir):
        raise ToolError(f"the output folder '{a.outdir}' does not exist")
    options = Options(a.filter, a.texels, a.border, c.border_value(a.border_value), c.DEPTHS[a.depth])
    groups = plan(a)
    if not a.scheduler:
        return _report(groups, _local(groups, options, a.jobs), a.quiet)
    with _connect(a.scheduler, a.quiet) as client:
        return _report(groups, _dask(groups, options, client), a.quiet)


main = c.tool_main("mipwarp-batch", batch)


if __name__ == "__main__":
    sys.exit(main())
