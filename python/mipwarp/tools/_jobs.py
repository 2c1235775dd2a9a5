"""The unit of mipwarp-batch's work: the jobs of one source (a Group), run by
one worker, a local process or a Dask task, one result per job as it ends."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Iterator, NamedTuple

import numpy as np

from . import _common as c
from ._io import MAX_PIXELS, ToolError, write_image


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
    max_pixels: int = MAX_PIXELS  # a source's largest size (0: no limit)
    linear_light: bool | None = None  # --linear-light, --no-linear-light, or None: from each file


@dataclass
class Group:
    """The jobs of one source: its pyramid is made once for all of them."""
    input: str
    jobs: list[Job] = field(default_factory=list)


class JobResult(NamedTuple):
    input: str
    output: str
    error: str | None  # None: written
    seconds: float     # the job's time in its worker; the first job's includes reading the source


def run_jobs(group: Group, options: Options) -> Iterator[JobResult]:
    """Runs the jobs of one source, yielding each one's result as it ends.
    A top-level function, so that process pools and Dask can ship it."""
    start = time.perf_counter()
    try:
        source = c.read_source(group.input, options.max_pixels, options.linear_light)
    except (ToolError, ValueError, OSError) as e:
        why = " ".join(str(e).split())
        why = why if group.input in why else f"{group.input}: {why}"  # the input named once
        for job in group.jobs:
            yield JobResult(group.input, job.output, why, time.perf_counter() - start)
        return
    for job in group.jobs:
        try:
            M = np.array(job.homography, dtype=np.float64).reshape(3, 3)
            size = job.size if job.size != (0, 0) else (source.level0.shape[1], source.level0.shape[0])
            result = c.warp(source, M, size, options.filter, options.texels, options.border, options.value)
            write_image(job.output, c.stored(result, source, job.output), options.depth or source.format)
            error = None
        except (ToolError, ValueError, OSError) as e:
            error = " ".join(str(e).split())
        yield JobResult(group.input, job.output, error, time.perf_counter() - start)
        start = time.perf_counter()


def run_group(group: Group, options: Options) -> list[JobResult]:
    """Every result of run_jobs at once: a Dask task's value."""
    return list(run_jobs(group, options))
