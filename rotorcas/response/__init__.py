"""Unbalance response: amplitude and phase against speed at probes, Bode and polar plots,
deflected shapes and the API 684 amplification factors and separation margins.

``rc.unbalance_response(rotor, speeds)`` (:mod:`rotorcas.response.unbalance`) is the
synchronous response to the rotor's unbalances: linear (films linearised at each speed's
equilibrium, one sparse factorisation per speed, :mod:`rotorcas.response.solve`) or, with
``nonlinearity="film"`` etc., the 1X harmonic of the periodic orbit followed by
:func:`rotorcas.continuation`.  The result (:mod:`rotorcas.response.result`) draws its
figures (:mod:`rotorcas.response.figures`) and holds the API 684 table
(:mod:`rotorcas.response.api684`); :mod:`rotorcas.response.run` reads a ``[response]``
table and runs it.
"""

from .api684 import ResponsePeak, actual_margin, required_margin
from .result import DeflectedShape, UnbalanceResponse
from .run import options_from_table, run_response
from .unbalance import unbalance_response

__all__ = [
    "DeflectedShape",
    "ResponsePeak",
    "UnbalanceResponse",
    "actual_margin",
    "options_from_table",
    "required_margin",
    "run_response",
    "unbalance_response",
]
