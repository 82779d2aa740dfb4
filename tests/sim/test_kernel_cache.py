"""The numba cache is keyed by the package sources, and the cache switch is temporary."""

from pathlib import Path

from numba.core import config

from keepaway_sim import kernel_cache


def test_cache_dir_is_named_after_the_sources():
    d = kernel_cache.cache_dir()
    assert d.name == "keepaway_sim-" + kernel_cache.source_hash()[:16]
    assert kernel_cache.source_hash() == kernel_cache.source_hash()


def test_kernel_cache_context_restores_numba_config():
    before = config.CACHE_DIR
    with kernel_cache.kernel_cache() as path:
        assert config.CACHE_DIR == str(path)
    assert config.CACHE_DIR == before


def test_kernel_sources_are_the_modules_kernels_can_reach():
    names = {p.name for p in kernel_cache.kernel_sources()}
    assert {"skills.py", "cycle.py", "perception.py", "layout.py", "params.py"} <= names
    assert not names & {"game.py", "env.py", "kernel_cache.py", "__init__.py", "render.py"}


def test_hash_follows_kernel_sources_only(tmp_path):
    import shutil

    pkg = tmp_path / "keepaway_sim"
    shutil.copytree(Path(kernel_cache.__file__).parent, pkg,
                    ignore=shutil.ignore_patterns("__pycache__", "cli", "ros"))
    before = kernel_cache.source_hash(pkg)
    (pkg / "game.py").write_text((pkg / "game.py").read_text() + "\n# not kernel code\n")
    (pkg / "extra.py").write_text("X = 1\n")
    assert kernel_cache.source_hash(pkg) == before
    (pkg / "layout.py").write_text((pkg / "layout.py").read_text() + "\nNEW_SLOT = 99\n")
    changed = kernel_cache.source_hash(pkg)
    assert changed != before
    skills = pkg / "skills.py"
    skills.write_text(skills.read_text().replace(
        "from keepaway_sim import layout as L", "from keepaway_sim import layout as L, extra"))
    assert "extra.py" in {p.name for p in kernel_cache.kernel_sources(pkg)}
    with_extra = kernel_cache.source_hash(pkg)
    (pkg / "extra.py").write_text("X = 2\n")
    assert kernel_cache.source_hash(pkg) not in (with_extra, changed)
    (pkg / "broken.py").write_text("def (:\n")
    assert len(kernel_cache.kernel_sources(pkg)) == len(list(pkg.glob("*.py")))
