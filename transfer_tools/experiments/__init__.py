"""Experiments: scenario configs, trial runner, statistics and reports (issue 7)."""
