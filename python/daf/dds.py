"""daf.dds: see docs/python.md. A thin binding: python/src/dds_module.cpp."""
from daf._dds import *  # noqa: F401,F403
from daf._dds import __doc__  # noqa: F401
