"""benchmarks/fidelity_pooled.py: variants parse into KeepawayParams overrides (bad ones are one
clear error), and a variant equal to the base gives the base's episodes and a zero difference."""

import pytest
from benchmark_script import load_benchmark


@pytest.fixture(scope="module")
def fp():
    return load_benchmark("fidelity_pooled")


def test_variants_parse_into_keepaway_overrides(fp):
    assert fp.parse_variant("b=reset_keeps_body=True,hold_taker_dist=4.5") == (
        "b", {"reset_keeps_body": True, "hold_taker_dist": 4.5})
    assert fp.parse_variant("p=perception=exact") == ("p", {"perception": "exact"})
    for bad, what in [("b", "expected NAME"), ("b=nope=True", "'nope' is not"),
                      ("b=reset_keeps_body=yes", "True or False"),
                      ("b=take_cycles=-1", "finite number >= 0")]:
        with pytest.raises(ValueError, match=what):
            fp.parse_variant(bad)


def test_a_variant_equal_to_the_base_repeats_its_episodes(fp, capsys):
    assert fp.main(["--policy", "always_hold", "--seeds", "2", "--episodes", "20",
                    "--variant", "same=reset_keeps_body=False"]) == 0
    out = capsys.readouterr().out
    rows = [r for r in out.splitlines() if r.startswith("| base ") or r.startswith("| same {")]
    assert len(rows) == 2
    assert rows[0].split("|")[2:6] == rows[1].split("|")[2:6]
    diff = next(r for r in out.splitlines() if r.startswith("| same |"))
    assert "+0.00 [" in diff and "0 of 2" in diff


def test_bad_arguments_exit_2_with_one_line(fp, capsys):
    assert fp.main(["--seeds", "1"]) == 2
    assert fp.main(["--variant", "x=nope=1"]) == 2
    assert fp.main(["--stamina", "nan"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(e.startswith("fidelity_pooled: error:") for e in err)
