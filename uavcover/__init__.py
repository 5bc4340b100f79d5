"""uavcover: energy-constrained receding-horizon coverage planning for small fixed-wing UAVs."""

from . import arithmetic  # noqa: F401 (first: it pins the arithmetic before numpy loads)

__version__ = "0.1.0"
