"""The active-set iterations of the complementarity films, unrolled until they settle.

The Swift-Stieber and Elrod-Adams films find their active sets (film / cavitated nodes) by
iterating ``mask <- next_mask(P, mask)``, ``P <- solve(mask)`` a fixed number of times in an
MX graph.  Once an update leaves the mask unchanged the iteration is stationary (``solve``
is a deterministic function of the mask alone, so the pressures already solved on that mask
are those of the unrolled loop, and the update that finds it unchanged keeps them instead
of solving again), and every further iteration is skipped by a switch
(``Function.conditional``, which evaluates only the branch it takes): the result is the
fully unrolled one, bit for bit, at the cost of the iterations actually needed.  A mask
that cycles never settles, so nothing is skipped and the result is again the unrolled one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import casadi as ca

__all__ = ["until_settled"]


def until_settled(name: str, params: Sequence[ca.MX], values: Sequence[ca.MX],
                  solve: Callable[[ca.MX], ca.MX], next_mask: Callable[[ca.MX, ca.MX], ca.MX],
                  P0: ca.MX, mask0: ca.MX | ca.DM, iterations: int) -> tuple[ca.MX, ca.MX]:
    """``(P, mask)`` after at most ``iterations`` (>= 1) of ``mask <- next_mask(P, mask)``,
    ``P <- solve(mask)`` from ``(P0, mask0)``, stopping once an update leaves the mask
    unchanged.

    ``solve`` and ``next_mask`` build MX expressions of the symbols ``params`` (and of
    their arguments); ``values`` are what the symbols stand for in the caller's graph.
    ``P0`` is ``solve(mask0)`` (an update that leaves the mask unchanged keeps the
    pressures it has: one solve fewer per call, 5-10 % of a 144 x 8 film's force +
    Jacobian).
    """
    nP, nm = P0.shape[0], mask0.shape[0]
    x = ca.MX.sym("x", nP + nm + 1)  # (P, mask, settled)
    P, mask = x[:nP], x[nP : nP + nm]
    new = next_mask(P, mask)
    settled = ca.mmax(ca.fabs(new - mask)) < 0.5
    # the update that finds the mask unchanged keeps the pressures solved on it
    m_sym, P_sym = ca.MX.sym("mask", nm), ca.MX.sym("P", nP)
    solved = ca.Function(f"{name}_solve", [*params, m_sym, P_sym], [solve(m_sym)])
    kept_P = ca.Function(f"{name}_keep", [*params, m_sym, P_sym], [P_sym])
    resolve = ca.Function.conditional(f"{name}_unless_unchanged", [solved], kept_P)
    step = ca.Function(f"{name}_step", [*params, x],
                       [ca.vertcat(resolve(settled, *params, new, P), new, settled)])
    kept = ca.Function(f"{name}_kept", [*params, x], [x])
    switch = ca.Function.conditional(f"{name}_unless_settled", [step], kept)
    xk = ca.vertcat(P0, mask0, 0.0)
    for _ in range(iterations):
        xk = switch(xk[-1], *values, xk)
    return xk[:nP], xk[nP : nP + nm]
