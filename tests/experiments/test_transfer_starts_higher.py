"""A user's transfer scenario (Algorithm 2c from the hand-coded keepers) starts above the
untrained target, significantly, and its claim reads "agree"."""

import json

import pytest

from transfer_tools.experiments import cli

pytestmark = pytest.mark.timeout(1800)  # a CPU-bound learning run beside other test workers

USER_SCENARIO = """
# A user's scenario in the shipped format: Algorithm 2c from the hand-coded benchmark keepers.
name: hand_coded_to_rbf
trials: 6
block_hours: 0.05
arms:
  - name: hand_coded_to_rbf
    source: {representation: hand_coded, hours: 0}   # a fixed policy: nothing to train
    collect: {tuples: 3000}
    method: policy_to_value
    method_params: {passes: 6, factor: 0.5, holdout: 0.0}
    target: {representation: rbf, hours: 0.05}
  - name: rbf
    target: {representation: rbf, hours: 0.05}
comparisons:
  - {transfer: hand_coded_to_rbf, baseline: rbf}
claims:
  - {text: "starts higher", metric: starts_higher}
"""


def test_transfer_from_a_good_source_starts_above_the_untrained_target(tmp_path):
    """Robust on a small run only with a strong source: hand-coded keepers hold about twice as
    long as untrained rbf keepers, and 2c passes that on (tiny learned sources do not)."""
    path = tmp_path / "hand_coded_to_rbf.yaml"
    path.write_text(USER_SCENARIO)
    assert cli.main([str(path), "--workers", "1", "-q", "--out", str(tmp_path / "o")]) == 0
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    first = summary["comparisons"][0]["target"]
    assert first["transfer_first_s"] > first["baseline_first_s"] + 1.5
    assert first["first_block_p"] < 0.05
    assert summary["claims"][0]["verdict"] == "agree"
