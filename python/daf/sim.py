"""daf.sim: see docs/python.md. A thin binding: python/src/sim_module.cpp."""
from daf._sim import *  # noqa: F401,F403
from daf._sim import __doc__  # noqa: F401
