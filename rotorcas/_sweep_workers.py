"""The worker side of :func:`rotorcas.sweep` and the executor that runs it.

What a worker computes: :func:`solve_block` solves every misalignment at one speed and
:func:`retry_point` a failed point again from its converged neighbours' solutions, each point
under its ``timeout`` (:func:`_time_limit`, SIGALRM); both return :class:`_Point` records
(a point's table rows, and the seed a neighbour's retry starts from, or the reason it
failed).  They are module-level functions so that a process pool can pickle them, and each
worker keeps the rotor's compiled functions in :data:`_WORKER_CACHE` across the blocks it
gets.

How the parent runs them: :func:`_executor` turns the ``executor`` argument into a pool
(a process pool made here, whose workers :func:`_init_worker` sets up, any
``concurrent.futures.Executor`` or a Dask client's executor) or None (serial), and
:class:`_Runner` hands it :class:`_Task` calls, polls the futures, gives up a block past
its deadline (``n_points * timeout + grace``), turns a cancelled future or a None answer
into the task's failed rows, and stops the pool's workers (:func:`_stop`) when the sweep
fails or is interrupted.

:mod:`rotorcas.sweeps` (the grid, the retry rounds and the table) imports this module,
never the reverse.
"""

from __future__ import annotations

import contextlib
import logging
import os
import pickle
import signal
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import (
    FIRST_COMPLETED,
    BrokenExecutor,
    Executor,
    Future,
    ProcessPoolExecutor,
    wait,
)
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validate import fmt
from .errors import ConvergenceError, ModelError, RotorcasError

#: the exceptions of a solve that make a point a failed row; anything else is a bug and stops
#: the sweep
POINT_ERRORS: tuple[type[BaseException], ...] = (RotorcasError, np.linalg.LinAlgError,
                                                 ArithmeticError, TimeoutError)

#: how often (s) the parent looks at the clock and for cancelled futures while it waits
_POLL = 0.2

#: a worker's rotor and compiled functions, by the rotor's pickle hash and nonlinearity
_WORKER_CACHE: dict[str, Any] = {}

log = logging.getLogger("rotorcas")


# -- what a worker computes -----------------------------------------------------------------
def _offsets(model: Any, value: Any, coupling: int) -> np.ndarray:
    b = model.offsets.copy()
    if value is None:  # the rotor's own misalignment (or none: a rotor without couplings)
        return b
    v = np.atleast_1d(np.asarray(value, dtype=float))
    four = np.zeros(4)
    if v.size == 1:
        four[0] = v[0]
    elif v.size == 4:
        four = v
    else:
        raise ModelError(f"a misalignment must be a number (parallel Y, m) or 4 offsets "
                         f"(y, z, rot_y, rot_z), got {fmt(value)}")
    b[4 * coupling : 4 * coupling + 4] = four
    return b


def _label(value: Any, b: np.ndarray, coupling: int) -> float:
    """The misalignment column's value: the parallel Y offset, m."""
    if value is not None:
        return float(np.atleast_1d(np.asarray(value, dtype=float))[0])
    return float(b[4 * coupling]) if b.size else 0.0


def _where(speed: float, label: float) -> str:
    return f"sweep point speed={speed:g} rad/s, misalignment={label:g} m"


def _reason(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


@dataclass
class _Seed:
    """What a failed neighbour's retry starts from: a converged point's offsets and journal
    positions, and (periodic) its orbit's period and coefficients."""

    speed: float
    label: float
    offsets: np.ndarray
    journals: np.ndarray
    period: float = 0.0
    period_multiple: int = 1
    coefficients: np.ndarray | None = None


@dataclass
class _Point:
    """One grid point's answer as a worker returns it: its rows, and a seed if it converged
    or the reason it failed."""

    speed: float
    index: int  # position in the misalignment list
    rows: list[dict[str, Any]]
    seed: _Seed | None = None
    reason: str = ""


@contextlib.contextmanager
def _time_limit(seconds: float | None) -> Iterator[None]:
    """Raise TimeoutError in the block after ``seconds`` (SIGALRM: the main thread of a
    process only, and only when nobody else uses the alarm; elsewhere the parent's deadline
    on the block is the limit)."""
    if (seconds is None or not hasattr(signal, "setitimer")
            or threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGALRM) not in (signal.SIG_DFL, signal.SIG_IGN)):
        yield
        return

    def fire(signum: int, frame: Any) -> None:
        raise TimeoutError(f"no answer within timeout={seconds:g} s")

    old = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _worker_state(key: str, payload: bytes, nonlinearity: str) -> Any:
    state = _WORKER_CACHE.get(key)
    if state is None:
        from .periodic.family import RotorFamily

        rotor = pickle.loads(payload)
        state = {"rotor": rotor, "family": RotorFamily(rotor, nonlinearity)}
        _WORKER_CACHE[key] = state
    return state


def _stations(model: Any, x: float | None) -> list[float]:
    return [x] if x is not None else [float(xb) for _, xb, _ in model.bearings]


def _static_rows(model: Any, speed: float, label: float, s: np.ndarray | None,
                 retried_from: str = "", reason: str = "") -> list[dict[str, Any]]:
    """One row per bearing; ``s`` None: the NaN rows of a failed point."""
    rows = []
    for j, (_, xb, brg) in enumerate(model.bearings):
        if s is None:
            y = z = ecc = theta = F0 = float("nan")
        else:
            y, z = float(s[2 * j]), float(s[2 * j + 1])
            F = np.asarray(brg.force(y, z, 0.0, 0.0, speed), dtype=float)
            ecc, theta = np.hypot(y, z) / brg.clearance, float(np.degrees(np.arctan2(F[1], F[0])))
            F0 = float(np.hypot(*F))
        rows.append({"speed_rad_s": speed, "misalignment_m": label, "bearing_x_m": xb,
                     "y_m": y, "z_m": z, "eccentricity": ecc, "theta_deg": theta,
                     "F_J0_N": F0, "retried_from": retried_from, "reason": reason})
    return rows


def _orbit_rows(model: Any, speed: float, label: float, orb: Any, x: float | None, n: int,
                cold: bool = False, retried_from: str = "", reason: str = ""
                ) -> list[dict[str, Any]]:
    """One row per station and harmonic; ``orb`` None: the NaN rows of a failed point."""
    rows = []
    nan = np.full((n, 2), np.nan)
    for xs in _stations(model, x):
        h = orb.harmonics(xs, n) if orb is not None else None
        amp, ph = (h.amplitude, h.phase) if h is not None else (nan, nan)
        for k in range(n):
            rows.append({"speed_rad_s": speed, "misalignment_m": label, "x_m": xs,
                         "harmonic": k + 1, "amplitude_y_m": amp[k, 0],
                         "amplitude_z_m": amp[k, 1], "phase_y_rad": ph[k, 0],
                         "phase_z_rad": ph[k, 1],
                         "stable": _stable(orb.stable) if orb is not None else None,
                         "cold_start": cold, "retried_from": retried_from, "reason": reason})
    return rows


def _failed(analysis: str, model: Any, speed: float, index: int, label: float,
            x: float | None, n: int, reason: str) -> _Point:
    rows = (_static_rows(model, speed, label, None, reason=reason) if analysis == "static"
            else _orbit_rows(model, speed, label, None, x, n, reason=reason))
    return _Point(speed, index, rows, reason=reason)


def _orbit_seed(orb: Any, speed: float, label: float, b: np.ndarray,
                s: np.ndarray) -> _Seed:
    return _Seed(speed, label, b, s, orb.period, orb.period_multiple,
                 np.asarray(orb.coefficients))


def _periodic_point(fam: Any, speed: float, b: np.ndarray, guess: Any
                    ) -> tuple[Any, np.ndarray, bool]:
    """(orbit, journal positions, cold): from ``guess`` (the previous misalignment's orbit),
    then, if that fails, from the linear response."""
    from .periodic import periodic_orbit

    system = fam(speed, b)
    s, _ = fam.journals(speed, b)
    try:
        return periodic_orbit(system, guess=guess), s, False
    except ConvergenceError as exc:
        if guess is None:
            raise
        # the previous misalignment's orbit can be too far from this one: a point fails
        # only if it fails on its own too
        log.info("sweep point speed=%g rad/s: the warm start failed (%s); solving it cold",
                 speed, exc)
        try:
            return periodic_orbit(system), s, True
        except ConvergenceError as exc2:
            raise ConvergenceError(f"{exc2} (warm-started from the previous misalignment "
                                   "and from the linear response)") from None


def solve_block(key: str, payload: bytes, analysis: str, nonlinearity: str, speed: float,
                misalignments: list[Any], coupling: int, x: float | None,
                n_harmonics: int, timeout: float | None = None) -> list[_Point]:
    """All misalignments at one speed: the task :func:`rotorcas.sweep` hands its workers.

    Parameters
    ----------
    key, payload : str, bytes
        The pickled rotor family and its cache key in the worker (:data:`_WORKER_CACHE`).
    analysis, nonlinearity : str
        "static" or "periodic"; the film model of the orbits.
    speed : float
        The speed, rad/s.
    misalignments : list
        The misalignment values of the sweep, in order (each a scalar or per-bearing).
    coupling : int
        The index of the coupling they apply to.
    x : float or None
        The station the periodic rows report the orbit at (None: every bearing).
    n_harmonics : int
        Harmonics reported per orbit.
    timeout : float, optional
        Seconds each point may take (SIGALRM in the worker's main thread).

    Returns
    -------
    list of _Point
        One per misalignment, in order: its table rows and the seed a neighbour's retry
        may start from, or its NaN rows and the reason it failed (an error of
        :data:`POINT_ERRORS`).

    Raises
    ------
    Exception
        Any other error (a bug), noted with the point where it happened: the sweep stops.
    """
    state = _worker_state(f"{key}:{nonlinearity}", payload, nonlinearity)
    fam = state["family"]
    fam.forget()  # a block's answer must not depend on which worker ran which block before
    model = fam.model
    out: list[_Point] = []
    guess = None
    for i, mis in enumerate(misalignments):
        b = _offsets(model, mis, coupling)
        label = _label(mis, b, coupling)
        try:
            with _time_limit(timeout):
                if analysis == "static":
                    s, _ = fam.journals(speed, b)
                    out.append(_Point(speed, i, _static_rows(model, speed, label, s),
                                      _Seed(speed, label, b, s)))
                else:
                    orb, s, cold = _periodic_point(fam, speed, b, guess)
                    guess = orb
                    out.append(_Point(speed, i, _orbit_rows(model, speed, label, orb, x,
                                                            n_harmonics, cold),
                                      _orbit_seed(orb, speed, label, b, s)))
        except POINT_ERRORS as exc:
            log.info("%s failed: %s", _where(speed, label), exc)
            out.append(_failed(analysis, model, speed, i, label, x, n_harmonics,
                               _reason(exc)))
        except Exception as exc:  # a bug: stop the sweep, saying where
            exc.add_note(f"at the {_where(speed, label)}")
            raise
    return out


def _from_seed(fam: Any, analysis: str, speed: float, b: np.ndarray, seed: _Seed,
               midpoint: bool) -> tuple[Any, np.ndarray]:
    """The point solved from a neighbour's solution, directly or through the midpoint
    between them (a two-step continuation): (orbit or None, journal positions)."""
    steps = [(speed, b)]
    if midpoint:
        steps.insert(0, (0.5 * (speed + seed.speed), 0.5 * (b + seed.offsets)))
    s = seed.journals
    if analysis == "static":
        for w, bb in steps:
            s, _, _ = fam.statics.solve(w, bb, s0=s)
        return None, s
    from .periodic import PeriodicOrbit, periodic_orbit

    if seed.coefficients is None:
        raise ModelError("a periodic retry needs a neighbour's orbit, got a static seed")
    guess = PeriodicOrbit(speed=seed.speed, period=seed.period,
                          period_multiple=seed.period_multiple, method="fourier",
                          coefficients=seed.coefficients,
                          floquet_multipliers=np.zeros(0, complex), stable=None,
                          stability_loss=None, system=fam(seed.speed, seed.offsets))
    for k, (w, bb) in enumerate(steps):
        last = k == len(steps) - 1
        guess = periodic_orbit(fam(w, bb), guess=guess, floquet=last)
    s, _ = fam.journals(speed, b)
    return guess, s


def retry_point(key: str, payload: bytes, analysis: str, nonlinearity: str, speed: float,
                index: int, mis: Any, coupling: int, x: float | None, n_harmonics: int,
                timeout: float | None, reason: str, seeds: list[_Seed]) -> _Point:
    """A failed point again, from each converged neighbour in turn; runs in a worker.

    Parameters
    ----------
    key, payload, analysis, nonlinearity, speed, coupling, x, n_harmonics, timeout
        As for :func:`solve_block`.
    index : int
        The point's position in the misalignment list.
    mis : Any
        Its misalignment value.
    reason : str
        Why it failed the first time.
    seeds : list of _Seed
        The converged neighbours' solutions, tried in turn, each directly and then through
        the midpoint between them.

    Returns
    -------
    _Point
        The point solved from the first seed that converges (its rows say which in
        ``retried_from``), or its NaN rows with ``reason`` and what each try gave.
    """
    fam = _worker_state(f"{key}:{nonlinearity}", payload, nonlinearity)["family"]
    fam.forget()
    model = fam.model
    b = _offsets(model, mis, coupling)
    label = _label(mis, b, coupling)
    tried = []
    for seed in seeds:
        frm = f"speed={seed.speed:g} rad/s, misalignment={seed.label:g} m"
        for midpoint in (False, True):
            try:
                with _time_limit(timeout):
                    orb, s = _from_seed(fam, analysis, speed, b, seed, midpoint)
            except POINT_ERRORS as exc:
                why = _reason(exc)
                tried.append(f"from {frm}{' via the midpoint' if midpoint else ''}: "
                             + ("the same error" if why == reason.split("; retried")[0]
                                else why))
                continue
            except Exception as exc:
                exc.add_note(f"at the {_where(speed, label)}, retried from {frm}")
                raise
            log.info("%s: converged from its neighbour at %s", _where(speed, label), frm)
            if orb is None:
                return _Point(speed, index, _static_rows(model, speed, label, s, frm),
                              _Seed(speed, label, b, s))
            return _Point(speed, index, _orbit_rows(model, speed, label, orb, x,
                                                    n_harmonics, retried_from=frm),
                          _orbit_seed(orb, speed, label, b, s))
    reason = f"{reason}; retried {'; '.join(tried)}"
    return _failed(analysis, model, speed, index, label, x, n_harmonics, reason)


def _stable(verdict: Any) -> Any:
    # None when the stability was not computed: unknown, not stable
    return None if verdict is None else bool(verdict)


# -- the parent's side: the executor ---------------------------------------------------------
def _init_worker() -> None:
    """Process-pool worker setup: Ctrl-C is the parent's to handle (it stops the workers),
    and BLAS runs on one thread (the pool is the parallelism)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    try:
        from threadpoolctl import threadpool_limits

        threadpool_limits(1)
    except ImportError:  # pragma: no cover - threadpoolctl comes with scipy's usual stacks
        pass

def _executor(executor: Any) -> tuple[Any, bool]:
    if executor is None:
        return ProcessPoolExecutor(max_workers=max(1, min(os.cpu_count() or 1, 4)),
                                   initializer=_init_worker), True
    if executor == "serial":
        return None, False
    if isinstance(executor, Executor):
        return executor, False
    if hasattr(executor, "get_executor") and hasattr(executor, "gather"):  # dask Client
        return executor.get_executor(), False
    raise ModelError("executor must be None (a process pool), 'serial', a "
                     "concurrent.futures.Executor or a dask.distributed.Client")


def _stop(pool: Any, futures: list[Future[Any]], owned: bool) -> None:
    """Cancel what has not started; a pool made here also has its running workers stopped
    (a block cannot be interrupted, and waiting for it would delay the report)."""
    for f in futures:
        f.cancel()
    if not owned:
        return
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        if proc.is_alive():
            proc.terminate()
    for proc in procs:
        proc.join(timeout=5)


@dataclass
class _Task:
    """A call for the executor; ``fallback(reason)`` is its answer when none comes."""

    fn: Callable[..., Any]
    args: tuple[Any, ...]
    what: str  # "the block at 300 rad/s"
    n_points: int
    fallback: Callable[[str], Any]


class _Runner:
    """Hands tasks to the executor (or runs them here) and turns a missing answer into the
    task's fallback; remembers whether a task was given up while still running.  With a
    ``timeout`` (s per point) a task is given up ``n_points * timeout + grace`` s after it
    started running."""

    def __init__(self, pool: Any, owned: bool, timeout: float | None, grace: float) -> None:
        self.pool, self.owned, self.timeout, self.grace = pool, owned, timeout, grace
        self.abandoned = False

    def run(self, tasks: list[_Task], progress: Any = None) -> list[Any]:
        if self.pool is None:
            out = []
            for k, t in enumerate(tasks):
                res = t.fn(*t.args)
                out.append(t.fallback(f"{t.what} returned None") if res is None else res)
                if progress is not None:
                    progress(k + 1, len(tasks))
            return out
        return self._gather(tasks, progress)

    def _settle(self, f: Future[Any], t: _Task) -> Any:
        if f.cancelled():
            return t.fallback(f"CancelledError: the executor cancelled {t.what}")
        exc = f.exception()
        if isinstance(exc, BrokenExecutor):
            raise ConvergenceError(
                f"a sweep worker process died (killed, out of memory or crashed) with "
                f"{t.what} pending; run the sweep with executor='serial' (--executor "
                "serial) to see the error", solver="sweep", status="worker died") from exc
        if exc is not None:
            exc.add_note(f"in {t.what} of the sweep")
            raise exc
        res = f.result()
        if res is None:
            return t.fallback(f"the worker returned None instead of {t.what}'s rows")
        return res

    def _gather(self, tasks: list[_Task], progress: Any) -> list[Any]:
        futures: list[Future[Any]] = []
        out: list[Any] = [None] * len(tasks)
        try:
            # submitted inside the try: a Ctrl-C while blocks are still being handed out
            # must stop the workers already running too (the pool's exit handler would
            # wait for them)
            for t in tasks:
                futures.append(self.pool.submit(t.fn, *t.args))
            index = {f: k for k, f in enumerate(futures)}
            started: dict[Future[Any], float] = {}
            pending = set(futures)
            while pending:
                # a future cancelled before an executor picked it up never counts as done
                # for wait(): look for those at every poll
                done, pending = wait(pending, timeout=_POLL, return_when=FIRST_COMPLETED)
                done |= {f for f in pending if f.cancelled()}
                pending -= done
                for f in done:
                    out[index[f]] = self._settle(f, tasks[index[f]])
                if self.timeout is not None:
                    self._deadlines(self.timeout, pending, started, index, tasks, out)
                if progress is not None and done:
                    progress(len(futures) - len(pending), len(futures))
        except BaseException:
            _stop(self.pool, futures, self.owned)
            raise
        return out

    def _deadlines(self, timeout: float, pending: set[Future[Any]],
                   started: dict[Future[Any], float], index: dict[Future[Any], int],
                   tasks: list[_Task], out: list[Any]) -> None:
        """Give up the tasks that have run past their deadline."""
        now = time.monotonic()
        for f in list(pending):
            if f.running():
                started.setdefault(f, now)
            t = tasks[index[f]]
            limit = t.n_points * timeout + self.grace
            if f in started and now - started[f] > limit:
                f.cancel()
                pending.discard(f)
                self.abandoned = True
                fate = ("its worker is stopped when the sweep ends" if self.owned
                        else "it may still be running in the executor")
                log.warning("sweep: %s gave no answer within %g s; %s", t.what, limit, fate)
                out[index[f]] = t.fallback(
                    f"TimeoutError: {t.what} gave no answer within {limit:g} s of starting "
                    f"(timeout={timeout:g} s per point, {t.n_points} points, plus "
                    f"{self.grace:g} s); {fate}")

    def close(self) -> None:
        if self.owned:
            if self.abandoned:  # a worker still runs a block given up: stop it, not wait
                _stop(self.pool, [], True)
            else:
                self.pool.shutdown()

