"""The kind of CPU a run's rows came from: read off /proc/cpuinfo and the libraries' code paths,
named the same on every machine of one kind and differently where anything that selects a code
path differs; manifests from before read as unrecorded."""

from drlbench.plan import cpu_kind

PROCESSOR = """processor\t: {}
vendor_id\t: AuthenticAMD
cpu family\t: 25
model\t\t: 1
model name\t: AMD EPYC
stepping\t: 1
flags\t\t: fpu sse2 avx2 fma
"""
CPUINFO = PROCESSOR.format(0) + "\n" + PROCESSOR.format(1)
PATHS = {"torch_capability": "AVX2", "mkl": True, "onednn": True, "numpy_simd": ["AVX2", "FMA3"]}


def test_a_kind_is_its_vendor_family_model_stepping_and_code_paths():
    kind = cpu_kind.record(CPUINFO, PATHS, environ={})
    assert (kind["vendor"], kind["model_name"], kind["family"], kind["model"], kind["stepping"]) == ("AuthenticAMD", "AMD EPYC", "25", "1", "1")
    assert kind["name"].startswith("amd-25-1-1-") and len(kind["name"]) == len("amd-25-1-1-") + 8
    assert kind["overrides"] == {} and kind["torch_capability"] == "AVX2"
    assert cpu_kind.record(CPUINFO.replace("fpu sse2 avx2 fma", "fma avx2 sse2 fpu"), PATHS, environ={})["name"] == kind["name"]  # flags as a set


def test_anything_that_selects_a_code_path_makes_another_kind():
    kind = cpu_kind.record(CPUINFO, PATHS, environ={})["name"]
    assert cpu_kind.record(CPUINFO.replace("avx2 fma", "avx2 avx512f fma"), PATHS, environ={})["name"] != kind
    assert cpu_kind.record(CPUINFO.replace("stepping\t: 1", "stepping\t: 2"), PATHS, environ={})["name"] != kind
    assert cpu_kind.record(CPUINFO, PATHS | {"torch_capability": "AVX512"}, environ={})["name"] != kind
    overridden = cpu_kind.record(CPUINFO, PATHS | {"torch_capability": "DEFAULT"}, environ={"ATEN_CPU_CAPABILITY": "default", "HOME": "/root"})
    assert overridden["overrides"] == {"ATEN_CPU_CAPABILITY": "default"} and overridden["name"] != kind


def test_this_machine_has_a_kind_and_old_manifests_are_unrecorded():
    here = cpu_kind.this_machine()
    assert here["name"] == cpu_kind.name_of(here) and here["torch_capability"]
    assert cpu_kind.kinds_of({"execution": {"allocations": [{"from_step": 0, "host": "n1", "slurm_job_id": None}]}}) == [cpu_kind.UNRECORDED]
    assert cpu_kind.kinds_of({"key": "written before executions were recorded"}) == [cpu_kind.UNRECORDED]
    assert cpu_kind.kinds_of({"execution": {"allocations": [{"cpu_kind": here}, {"cpu_kind": {"name": "intel-6-85-7-0badc0de"}}]}}) == [
        here["name"],
        "intel-6-85-7-0badc0de",
    ]
