"""arkad: robot manipulator kinematics and dynamics, NumPy in and out.

The compiled module ``arkad._arkad`` holds everything; this package re-exports it so that
``import arkad`` gives ``arkad.Model``, ``arkad.otg`` and the rest. ``__init__.pyi`` lists every
name with the shapes of its arrays.
"""

from ._arkad import *  # noqa: F401,F403
from ._arkad import __version__  # noqa: F401
