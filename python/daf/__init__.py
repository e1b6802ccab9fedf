"""The DAF stack from Python (docs/python.md).

    import daf.sim, daf.features, daf.model, daf.env, daf.dds

Each submodule is a thin binding over one of the stack's C++ libraries and
loads only what it needs: daf.sim and daf.features no LibTorch, daf.model no
DDS, daf.dds neither the simulator nor LibTorch.
"""
import importlib
import os

__all__ = ["sim", "features", "model", "env", "dds", "SOURCE_DIR"]

# The source tree this build came from: its config/ and models/ are the defaults.
SOURCE_DIR = os.environ.get("DAF_SOURCE_DIR", "@DAF_SOURCE_DIR@")


def __getattr__(name):  # import submodules on first use: `daf.sim` after `import daf`
    if name in ("sim", "features", "model", "env", "dds"):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'daf' has no attribute '{name}'")
