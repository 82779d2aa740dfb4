"""benchmarks/neat_population_quality.py: its checkpoints measure the generation they name, the
champion is that generation's highest-fitness genome, and a run is reproducible from its seed."""

import pytest
from benchmark_script import load_benchmark


@pytest.fixture(scope="module")
def npq():
    return load_benchmark("neat_population_quality")


def job(every_h=0.15):
    return ("small", {"pop_size": 6, "episodes_per_genome": 2}, 4, 0.6, every_h, 3, 4)


def test_checkpoints_are_spaced_by_training_hours_and_reproducible(npq):
    rows = npq.run_one(job())
    assert len(rows) >= 3
    hours = [r["hours"] for r in rows]
    assert hours == sorted(hours) and hours[-1] <= 0.6
    # checkpoint k at the first generation that starts after k x 0.15 h of training
    assert rows[0]["generation"] == 0
    assert all(r["hours"] > 0.15 * k for k, r in enumerate(rows))
    assert len(rows) >= int(hours[-1] / 0.15)
    assert len({r["generation"] for r in rows}) == len(rows)
    assert all(r["champion_fitness_s"] > 0 and r["population_best_s"] > 0 for r in rows)
    assert all(isinstance(r["best_survived"], bool) for r in rows[:-1])
    assert npq.run_one(job()) == rows


def test_champion_is_the_generations_fittest_genome(npq, monkeypatch):
    """The row's champion fitness is the maximum fitness of the generation it names."""
    from keeper_agents.representations import neat_policy
    seen = {}
    original = neat_policy.NeatPolicy._advance

    def spy(self, evaluate):
        seen[self.generation] = max(g.fitness for g in self.population.population.values())
        original(self, evaluate)
    monkeypatch.setattr(neat_policy.NeatPolicy, "_advance", spy)
    rows = npq.run_one(job(every_h=0.0001))
    assert rows
    for r in rows:
        assert r["champion_fitness_s"] == seen[r["generation"]]


def test_summary_table_has_a_row_per_window(npq):
    rows = [dict(variant="v", seed=s, hours=h, population_best_s=10.0 + s, population_mean_s=5.0,
                 champion_s=9.0, champion_fitness_s=12.0, best_survived=True, species=1)
            for s in (0, 1) for h in (5.0, 30.0)]
    lines = npq.summarise(rows, 25.0)
    assert len(lines) == 4
    assert "| v | (0, 25] | 10.50 +- 6.35 |" in lines[2]
    assert "(25, 50]" in lines[3]
