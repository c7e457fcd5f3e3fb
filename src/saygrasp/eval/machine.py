"""The machine a benchmark ran on, as its reports name it: the CPU model and how many cores."""

from __future__ import annotations

import os
import platform
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``), else what ``platform`` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def cpu_description() -> str:
    """"AMD EPYC 7B13, 2 cores": numerics and timings differ between CPUs, so every number names it."""
    return f"{cpu_model()}, {os.cpu_count()} cores"
