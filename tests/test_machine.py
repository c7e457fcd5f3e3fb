"""The machine a benchmark names: two CPUs with one model name are told apart by family and vector set."""

from saygrasp.eval.machine import cpu_description, cpu_features, parse_cpuinfo

ZEN5 = """processor\t: 0
vendor_id\t: AuthenticAMD
cpu family\t: 26
model name\t: AMD EPYC
flags\t\t: fpu sse4_2 avx avx2 avx512f avx512_vnni

processor\t: 1
cpu family\t: 99
model name\t: something else
"""
ZEN3 = ZEN5.replace("26", "25").replace(" avx512f avx512_vnni", "")
ARM = "processor\t: 0\nFeatures\t: fp asimd evtstrm\n"


def test_same_model_name_different_cpus_are_named_apart():
    assert cpu_features(parse_cpuinfo(ZEN5)) == "family 26, AVX-512"
    assert cpu_features(parse_cpuinfo(ZEN3)) == "family 25, AVX2"
    assert parse_cpuinfo(ZEN5)["model name"] == "AMD EPYC"  # the first processor's, not the last


def test_what_the_kernel_does_not_say_is_left_out():
    assert cpu_features(parse_cpuinfo(ARM)) == "NEON"
    assert cpu_features({}) == ""


def test_this_machine_is_named_with_its_cores():
    assert cpu_description().endswith(" cores")
