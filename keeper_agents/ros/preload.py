"""Load a heavy plugin's native libraries without holding the GIL (torch for `nn`).

CPython holds the GIL while it dlopens an extension, and libtorch's dlopen (its static
initialisers, a large file read under load) takes seconds: done by `import torch` on a
background thread it still stops the keeper's decision thread that long (measured 8-13 s under
load). Calling libc's dlopen through ctypes releases the GIL for the call, so the libraries load
beside the decisions; the later `import torch` finds them loaded.
"""

from __future__ import annotations

import ctypes
import importlib.util
import os

# the C++ libraries only: libtorch_python's initialisers use the Python C API (need the GIL)
TORCH_LIBS = ("libgomp.so.1", "libc10.so", "libtorch_cpu.so", "libtorch.so")
PLUGIN_PACKAGES = {"nn": "torch"}


def preload_for(representation: str) -> int:
    """Preload the native libraries the representation's plugin needs; how many were loaded.

    Best effort: anything missing or failing is left to the normal import."""
    package = PLUGIN_PACKAGES.get(representation)
    if package is None:
        return 0
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        return 0
    if spec is None or spec.origin is None:
        return 0
    libdir = os.path.join(os.path.dirname(spec.origin), "lib")
    try:
        libc = ctypes.CDLL(None)
        dlopen = libc.dlopen
    except (OSError, AttributeError):
        return 0
    dlopen.restype, dlopen.argtypes = ctypes.c_void_p, [ctypes.c_char_p, ctypes.c_int]
    loaded = 0
    for name in TORCH_LIBS:
        path = os.path.join(libdir, name)
        if os.path.isfile(path) and dlopen(path.encode(), os.RTLD_NOW | os.RTLD_GLOBAL):
            loaded += 1
    return loaded
