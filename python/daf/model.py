"""daf.model: see docs/python.md. A thin binding: python/src/model_module.cpp."""
from daf._model import *  # noqa: F401,F403
from daf._model import __doc__  # noqa: F401
