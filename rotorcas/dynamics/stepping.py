"""Fixed-step integration in compiled chunks, with progress reports and clean interrupts.

A one-step map ``step(x, t, *constants) -> (x_next, *diagnostics)`` (a CasADi Function) is
rolled into ``step.mapaccum(chunk)`` so that each chunk of steps runs inside CasADi; Python
only loops over chunks, calling ``progress(done, total)`` after each.  A progress callback
that returns False, or Ctrl-C, stops the run after the current chunk and returns what was
computed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["Progress", "bind_constants", "chunked", "outputs_or_interrupt", "run_chunks"]

Progress = Callable[[int, int], Any]


def outputs_or_interrupt(outputs: Sequence[Any] | None) -> Sequence[Any]:
    """The outputs of a compiled CasADi call, or KeyboardInterrupt if any is None.

    CasADi catches a Ctrl-C that arrives inside a compiled call and returns without
    outputs (None); raising the interrupt here lets :func:`chunked` keep the chunks done.
    """
    if outputs is None or any(o is None for o in outputs):
        raise KeyboardInterrupt
    return outputs


def chunked(n_steps: int, chunk: int, progress: Progress | None,
            advance: Callable[[int, int], None]) -> bool:
    """Call ``advance(done, m)`` for consecutive chunks of ``m`` steps until ``n_steps``;
    returns False if stopped early (the progress callback returned False, or Ctrl-C)."""
    done = 0
    try:
        while done < n_steps:
            m = min(chunk, n_steps - done)
            advance(done, m)
            done += m
            if progress is not None and progress(done, n_steps) is False:
                return done == n_steps
    except KeyboardInterrupt:
        return False
    return True


def bind_constants(step: ca.Function, constants: Sequence[Any]) -> ca.Function:
    """``bound_step(x, t)``: ``step`` with its constant inputs (after x and t) bound into
    the graph, so that a mapaccum of it does not copy every constant once per step."""
    xsym, tsym = ca.MX.sym("x", step.size1_in(0)), ca.MX.sym("t")
    called = step(xsym, tsym, *[ca.DM(c) for c in constants])
    bound: list[ca.MX] = list(called) if isinstance(called, tuple | list) else [called]
    return ca.Function("bound_step", [xsym, tsym], bound)


def run_chunks(
    step: ca.Function,
    x0: np.ndarray,
    t: np.ndarray,
    constants: Sequence[Any],
    chunk: int = 2000,
    progress: Progress | None = None,
) -> tuple[np.ndarray, list[np.ndarray], bool]:
    """Integrate from ``x0`` at ``t[0]`` over the grid ``t``.

    Returns ``(X, diagnostics, completed)``: X is (n_done, nx) including x0; diagnostics are
    arrays (n_done - 1, k) of the step's extra outputs.
    """
    n_steps = t.size - 1
    step = bind_constants(step, constants)
    xs = [np.asarray(x0, dtype=float).reshape(1, -1)]
    diags: list[list[np.ndarray]] = [[] for _ in range(step.n_out() - 1)]
    runners: dict[int, ca.Function] = {}
    state = {"x": xs[0].ravel()}

    def advance(done: int, m: int) -> None:
        if m not in runners:
            runners[m] = step.mapaccum("run", m)
        out = outputs_or_interrupt(
            runners[m].call([state["x"], t[done + 1 : done + 1 + m].reshape(1, -1)]))
        X = out[0].full().T
        xs.append(X)
        for k in range(1, step.n_out()):
            diags[k - 1].append(out[k].full().T)
        state["x"] = X[-1]

    completed = chunked(n_steps, chunk, progress, advance)
    X = np.vstack(xs)
    return X, [np.vstack(d) if d else np.zeros((0, 1)) for d in diags], completed
