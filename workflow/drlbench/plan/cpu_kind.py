"""Which kind of CPU made a run's rows: an execution record, never part of an identity or key.

Two machines of one kind give identical rows; two kinds give rows that agree at first and drift
apart with training, although both may report the same model name ("AMD EPYC") and both use
AVX-512 (README, "Reproducible"). So a kind is named by what selects the libraries' code paths:
the vendor, family, model and stepping, the CPU's flags, and the paths the run's libraries took
(torch's CPU capability, numpy's SIMD extensions found), with the environment variables that
override them. `record()` reads it off this machine; `name_of` is the short, stable name the
rest compares (the same on every node of one kind).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import platform
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

#: What a manifest written before kinds were recorded shows.
UNRECORDED = "unrecorded"
#: Environment variables that override a library's code path (a kind's record names those set).
OVERRIDES = (
    "ATEN_CPU_CAPABILITY",
    "MKL_CBWR",
    "MKL_ENABLE_INSTRUCTIONS",
    "ONEDNN_MAX_CPU_ISA",
    "DNNL_MAX_CPU_ISA",
    "OPENBLAS_CORETYPE",
    "NPY_DISABLE_CPU_FEATURES",
)


def _cpuinfo(text: str) -> dict[str, str]:
    """The first processor's fields of /proc/cpuinfo."""
    fields: dict[str, str] = {}
    for line in text.splitlines():
        if not line.strip():
            if fields:
                break
            continue
        name, _, value = line.partition(":")
        fields.setdefault(name.strip(), value.strip())
    return fields


def _code_paths() -> dict[str, Any]:
    """The code paths this process's libraries take here: torch's CPU capability (ATen's kernels),
    whether MKL and oneDNN are in use, and numpy's SIMD extensions found. Read off the modules
    this process has loaded (the planner loads neither: a library not loaded takes no path)."""
    torch, numpy = sys.modules.get("torch"), sys.modules.get("numpy")
    try:
        features = numpy._core._multiarray_umath.__cpu_features__ if numpy is not None else {}
    except AttributeError:  # another numpy's layout
        features = {}
    if torch is None:
        return {"torch_capability": "not loaded", "mkl": None, "onednn": None, "numpy_simd": sorted(n for n, found in features.items() if found)}
    return {
        "torch_capability": torch.backends.cpu.get_cpu_capability(),
        "mkl": torch.backends.mkl.is_available(),
        "onednn": torch.backends.mkldnn.is_available(),
        "numpy_simd": sorted(name for name, found in features.items() if found),
    }


def record(cpuinfo: str | None = None, paths: Mapping[str, Any] | None = None, environ: Mapping[str, str] = os.environ) -> dict[str, Any]:
    """This machine's CPU kind: vendor, model name, family/model/stepping, the SHA-256 of its flags,
    the code paths taken (`paths`: _code_paths by default) and the overrides set, and its `name`."""
    if cpuinfo is None:
        try:
            cpuinfo = Path("/proc/cpuinfo").read_text()
        except OSError:  # not Linux: what the platform says
            cpuinfo = f"vendor_id: {platform.processor() or platform.machine()}\n"
    fields = _cpuinfo(cpuinfo)
    flags = sorted(set((fields.get("flags") or fields.get("Features") or "").split()))
    kind = {
        "vendor": fields.get("vendor_id") or fields.get("CPU implementer") or platform.machine(),
        "model_name": fields.get("model name", ""),
        "family": fields.get("cpu family") or fields.get("CPU architecture", ""),
        "model": fields.get("model") or fields.get("CPU part", ""),
        "stepping": fields.get("stepping") or fields.get("CPU revision", ""),
        "flags_sha256": hashlib.sha256(" ".join(flags).encode()).hexdigest(),
        **dict(_code_paths() if paths is None else paths),
        "overrides": {name: environ[name] for name in OVERRIDES if name in environ},
    }
    return {"name": name_of(kind), **kind}


def name_of(kind: Mapping[str, Any]) -> str:
    """`<vendor>-<family>-<model>-<stepping>-<8 hex digits>`: the digits of everything else in
    the record (flags, code paths, overrides), so that kinds that differ anywhere differ here."""
    vendor = {"GenuineIntel": "intel", "AuthenticAMD": "amd"}.get(kind["vendor"], str(kind["vendor"]).lower().replace(" ", ""))
    rest = {key: value for key, value in kind.items() if key not in ("name", "vendor", "model_name", "family", "model", "stepping")}
    digest = hashlib.sha256(json.dumps(rest, sort_keys=True).encode()).hexdigest()[:8]
    return f"{vendor}-{kind['family']}-{kind['model']}-{kind['stepping']}-{digest}"


@functools.cache
def this_machine() -> dict[str, Any]:
    """record() of this process, read once: call it where torch and numpy are loaded (training)."""
    return record()


def kinds_of(manifest: Mapping[str, Any]) -> list[str]:
    """The names of the kinds a finished run's allocations ran on, in order, one per allocation
    (UNRECORDED for one whose manifest predates the record)."""
    return names_of(manifest.get("execution", {}).get("allocations") or [{}])


def names_of(allocations: list[Mapping[str, Any]]) -> list[str]:
    """The kind's name of each allocation record (execution.allocations' entries), UNRECORDED where
    it has none."""
    return [allocation.get("cpu_kind", {}).get("name", UNRECORDED) for allocation in allocations]
