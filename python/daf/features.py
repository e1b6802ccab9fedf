"""daf.features: see docs/python.md. A thin binding: python/src/features_module.cpp."""
from daf._features import *  # noqa: F401,F403
from daf._features import __doc__  # noqa: F401
