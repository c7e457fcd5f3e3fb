"""The machine a benchmark ran on, as its reports name it: the CPU model, its family and widest vector
instructions, and how many cores.

The model name alone does not tell these machines apart: two "AMD EPYC" machines (one with AVX2 only,
one of CPU family 26 with AVX-512) ran the spoken session turn 1.4 s and 0.95 s (docs/session_speed.md),
so the family and the vector set are named too.
"""

from __future__ import annotations

import os
import platform
from pathlib import Path

# Widest first: the first one the CPU has is named.
VECTOR_SETS = (("avx512f", "AVX-512"), ("avx2", "AVX2"), ("avx", "AVX"), ("sse4_2", "SSE4.2"), ("asimd", "NEON"))


def parse_cpuinfo(text: str) -> dict[str, str]:
    """The first processor's fields of a ``/proc/cpuinfo`` text."""
    fields: dict[str, str] = {}
    for line in text.splitlines():
        if not line.strip():
            if fields:
                break
            continue
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())
    return fields


def _cpuinfo() -> dict[str, str]:
    """This machine's first processor (empty where the kernel has no ``/proc/cpuinfo``)."""
    try:
        return parse_cpuinfo(Path("/proc/cpuinfo").read_text())
    except OSError:
        return {}


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``), else what ``platform`` knows."""
    return _cpuinfo().get("model name") or platform.processor() or platform.machine() or "unknown CPU"


def cpu_features(info: dict[str, str] | None = None) -> str:
    """"family 26, AVX-512": the CPU family and its widest vector set, or "" where the kernel does not say.
    ``info``: ``parse_cpuinfo``'s fields (default: this machine's)."""
    info = _cpuinfo() if info is None else info
    flags = set((info.get("flags") or info.get("Features") or "").split())
    parts = [f"family {info['cpu family']}"] if info.get("cpu family") else []
    parts += [name for flag, name in VECTOR_SETS if flag in flags][:1]
    return ", ".join(parts)


def cpu_description() -> str:
    """"AMD EPYC (family 26, AVX-512), 2 cores": numerics and timings differ between CPUs, so every number
    names it."""
    features = cpu_features()
    return f"{cpu_model()}{f' ({features})' if features else ''}, {os.cpu_count()} cores"
