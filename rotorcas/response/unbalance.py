"""``unbalance_response``: the synchronous (1X) response to the rotor's unbalances over speed,
linear (:class:`~rotorcas.response.solve.LinearResponseSolver`, one sparse factorisation per
speed) or the 1X harmonic of the periodic orbit followed by the continuation
(:func:`~rotorcas.response.solve.continuation_response`), as an
:class:`~rotorcas.response.result.UnbalanceResponse`."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from .._validate import choice
from ..dynamics.system import NONLINEARITIES
from ..errors import ModelError
from ..model.rotor import Rotor
from ..units import speeds_to_rad_s
from .result import AMPLITUDE_KINDS, UnbalanceResponse, parse_probes
from .solve import LinearResponseSolver, continuation_response

__all__ = ["REFINE_PHASES_DEG", "unbalance_response"]

#: the phase offsets (deg, from the peak) of the speeds added around each response peak:
#: speed = N_c + (N_2 - N_1) / 2 tan(offset), evenly spaced in phase as a single mode's
#: phase runs (45 deg at each half-power point), so each resonance circle of the polar plot
#: is drawn in 4 deg steps of its phase
REFINE_PHASES_DEG = np.arange(-84.0, 84.5, 4.0)


def unbalance_response(
    rotor: Rotor,
    speeds: Any,
    probes: Any = None,
    nonlinearity: str = "linear",
    amplitude: str = "0-pk",
    operating_range: tuple[Any, Any] | None = None,
    units: str = "rad/s",
    continuation_options: Mapping[str, Any] | None = None,
    refine: bool = True,
) -> UnbalanceResponse:
    """Synchronous (1X) response to the rotor's unbalances over ``speeds``.

    Parameters
    ----------
    rotor : Rotor
        The rotor with at least one unbalance.  Oil films are linearised at the static
        equilibrium of each speed (warm-started along the speeds).
    speeds : array_like
        Spin speeds in ``units`` (or strings such as "4775rpm"); for a linear response any
        order, for a nonlinear one the range followed by the continuation.
    probes : sequence, optional
        (x, angle) with the angle in rad from +Y towards +Z, (x, "major") or (x, "minor")
        for the axes of the 1X orbit ellipse, (x, angle, name), dicts {x, angle_deg, name}
        or :class:`Probe`.  Default: Y and Z probes at every disk and bearing.
    nonlinearity : {"linear", "quadratic", "quadratic-full", "film"}
        "linear": the receptance at each speed.  Otherwise the periodic orbit followed by
        :func:`rotorcas.continuation` (its 1X harmonic, at the branch's own speeds; its
        step is the largest spacing of ``speeds`` unless ``continuation_options`` say).  A
        rotor without oil films is linear whatever is asked: its response is the linear one
        (``info["requested_nonlinearity"]`` records the request).
    amplitude : {"0-pk", "pk-pk"}
        Zero-to-peak (default) or peak-to-peak; stated in every label and column name.
    operating_range : (min, max), optional
        Operating speed range in ``units``, for the API 684 separation margins.
    units : {"rad/s", "rpm", "Hz"}
        Units of ``speeds`` and ``operating_range``.
    refine : bool
        Linear response: also solve at speeds around each response peak (its half-power
        band and beyond, :data:`REFINE_PHASES_DEG`, inside the range of ``speeds``), kept
        apart as ``refined_speeds`` / ``refined_response``: the speeds asked for and their
        responses are unchanged (and the table and CSV hold only them), the figures draw both
        merged (:meth:`~rotorcas.response.result.UnbalanceResponse.curve`), so that a sharp
        peak is a smooth circle in the polar plot rather than a polygon of the grid's steps.

    Returns
    -------
    UnbalanceResponse
        Phase is a lag in degrees from the reference mark (see its docstring).

    Examples
    --------
    >>> import numpy as np, rotorcas as rc
    >>> rotor = rc.Rotor(beam="euler")
    >>> rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    >>> rotor.disk(0.3, mass=5.0, Ip=0.0, Id=0.0)
    >>> rotor.spring(0.3, cyy=20.0, czz=20.0)
    >>> rotor.support(0.0, "pinned"); rotor.support(0.6, "pinned")
    >>> rotor.unbalance(0.3, me=1e-4)
    >>> resp = rc.unbalance_response(rotor, np.linspace(10.0, 400.0, 40), probes=[(0.3, 0.0)])
    >>> c = resp.critical_speeds[0]            # the peak, with its API 684 AF
    >>> round(c.speed), round(c.af, 1)
    (254, 72.5)
    """
    choice("amplitude", amplitude, AMPLITUDE_KINDS)
    choice("nonlinearity", nonlinearity, NONLINEARITIES)
    if not isinstance(rotor, Rotor):
        raise ModelError(f"unbalance_response needs a Rotor, got {type(rotor).__name__}")
    w = speeds_to_rad_s(speeds, units, "speeds")
    if w.size == 0 or np.any(~np.isfinite(w)) or np.any(w < 0):
        raise ModelError(f"speeds must be finite and >= 0, got {speeds!r}")
    rng = _operating_range(operating_range, units)
    model = rotor.model
    probe_set = parse_probes(probes, model, [d.x for d in rotor.disks])
    info: dict[str, Any] = {}
    shape_at: Callable[[float], np.ndarray] | None = None
    if nonlinearity != "linear" and not model.bearings:
        # without oil films the equation of motion is linear whatever the model asked for
        # (and the continuation has no journals to follow)
        info["requested_nonlinearity"] = nonlinearity
        nonlinearity = "linear"
    if nonlinearity == "linear":
        solver = LinearResponseSolver(rotor)
        per = _linear_response(solver, w)
        shape_at = _solve_at(solver)
        X = per.sum(axis=1)
        speeds_out, stable = w, None
    else:
        speeds_out, X, branch = continuation_response(rotor, w, nonlinearity,
                                                      dict(continuation_options or {}))
        per, stable = None, np.asarray(branch.stable)
        info["bifurcations"] = [(b.kind, b.speed) for b in branch.bifurcations]
    result = UnbalanceResponse(speeds_out, X, probe_set, amplitude, nonlinearity, rng,
                               model.x.copy(), model, per, stable, info, shape_at)
    if nonlinearity == "linear" and refine:
        extra = refined_speeds(result.critical_speeds, w)
        # the speeds asked for were solved first: their warm starts, hence their values,
        # are those of the unrefined response
        Xr = _linear_response(solver, extra).sum(axis=1) if extra.size else \
            np.zeros((0, model.n_dofs), dtype=complex)
        peaks = result.critical_speeds
        result = UnbalanceResponse(speeds_out, X, probe_set, amplitude, nonlinearity, rng,
                                   model.x.copy(), model, per, stable, info, shape_at,
                                   refined_speeds=extra, refined_response=Xr)
        result.__dict__["critical_speeds"] = peaks  # found on the speeds asked for, as before
    return result


def refined_speeds(peaks: Any, grid: np.ndarray) -> np.ndarray:
    """The speeds added around each peak (rad/s, increasing): N_c + (N_2 - N_1) / 2
    tan(offset) for the offsets :data:`REFINE_PHASES_DEG` (a missing half-power side mirrors
    the known one; a peak without either is skipped), inside the grid's range and not
    closer than a quarter of the finest such step to a grid point or to each other (the
    peaks of several probes of one mode fall together)."""
    if grid.size < 2:
        return np.zeros(0)
    lo, hi = float(grid.min()), float(grid.max())
    t = np.tan(np.radians(REFINE_PHASES_DEG))
    step = float(np.min(np.diff(t)))
    sets, tol = [], np.inf
    for c in peaks:
        half = [abs(n - c.speed) for n in (c.n1, c.n2) if n is not None]
        if not half:
            continue
        h = 0.5 * (c.n2 - c.n1) if len(half) == 2 else half[0]
        if not h > 0:
            continue
        sets.append(c.speed + h * t)
        tol = min(tol, 0.25 * h * step)
    if not sets:
        return np.zeros(0)
    cand = np.sort(np.concatenate(sets))
    cand = cand[(cand > lo) & (cand < hi)]
    g = np.sort(grid)
    out: list[float] = []
    for v in cand:
        k = int(np.searchsorted(g, v))
        near = min(abs(v - g[j]) for j in (k - 1, k) if 0 <= j < g.size)
        if near < tol or (out and v - out[-1] < tol):
            continue
        out.append(float(v))
    return np.asarray(out)


def _operating_range(operating_range: tuple[Any, Any] | None, units: str
                     ) -> tuple[float, float] | None:
    """(min, max) in rad/s, checked, or None."""
    if operating_range is None:
        return None
    r = speeds_to_rad_s(operating_range, units, "operating_range")
    if r.size != 2 or not 0 < r[0] <= r[1]:
        raise ModelError(f"operating_range must be (min, max) with 0 < min <= max, got "
                         f"{operating_range!r}")
    return (float(r[0]), float(r[1]))


def _linear_response(solver: LinearResponseSolver, w: np.ndarray) -> np.ndarray:
    """The receptance route: the full response to each unbalance (speed, unbalance, DOF),
    the speeds taken in ascending order so that each equilibrium warm-starts the next."""
    model = solver.model
    order = np.argsort(w, kind="stable")
    Xr = np.zeros((w.size, solver.F.shape[0], solver.F.shape[1]), dtype=complex)
    s_prev = None
    for i in order:
        Xr[i], s_prev = solver.solve_reduced(float(w[i]), s_prev)
    # one product with the (sparse) constraint basis for every speed and unbalance
    n_unb = solver.F.shape[1]
    return np.asarray(solver.T @ Xr.transpose(1, 0, 2).reshape(Xr.shape[1], -1)).reshape(
        model.n_dofs, w.size, n_unb).transpose(1, 2, 0)


def _solve_at(solver: LinearResponseSolver) -> Callable[[float], np.ndarray]:
    """The full 1X response (n_dofs,) at any speed: the deflected shape."""

    def solve_at(s: float) -> np.ndarray:
        return solver.solve(s)[0].sum(axis=0)

    return solve_at
