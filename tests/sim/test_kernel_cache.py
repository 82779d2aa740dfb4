"""The numba cache is keyed by the package sources, and the cache switch is temporary."""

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
