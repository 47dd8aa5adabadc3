"""granpile: static granular piles in 2D, from Python (docs/python.md).

The compiled module `_granpile` is the C++ library itself; this package re-exports it.
"""

from ._granpile import *  # noqa: F401,F403
from ._granpile import InputError, Result, Scenario, ensemble, fields, run  # noqa: F401
