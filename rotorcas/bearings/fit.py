"""The paper's data route (section 2.3): load-deflection table -> rational f1, f2 -> F-hat.

A static load-deflection table gives, for each load (as ``S* = F_J0 / F_eta``), the
equilibrium eccentricity ratio ``eps0`` and angle ``gamma0`` of the journal from the Ybar axis
(Zbar along the static film force).  Eq. 9a-b, the force balance in the (Ybar, Zbar) frame,

    f1 cos g0 - f2 sin g0 = 0,    f1 sin g0 + f2 cos g0 = S*,

solve to ``f1 = S* sin g0``, ``f2 = S* cos g0``.  Eq. 10 as printed (``f1 = S* cos g0``,
``f2 = S* sin g0``) contradicts 9a-b and eq. 13 and is a typo: with the printed form the
journal would not be in equilibrium.  ``f1`` is the film force along the journal displacement
(negative: restoring) and ``f2`` the force 90 deg ahead of it in the direction of rotation, both
over F_eta.  Each is fitted by a rational function with 4th-order numerator and denominator
(eq. 11).  The bearing that uses the fit, F-hat of eq. 12-13, is
:class:`~rotorcas.bearings.FittedBearing` (``brg.fitted(fit)``), in
:mod:`rotorcas.bearings.fitted_bearing`.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, least_squares

from .._validate import finite, fmt, positive
from ..errors import ModelError
from .protocol import FilmModel

__all__ = [
    "FitResidual",
    "LoadDeflectionFit",
    "LoadDeflectionTable",
    "fit_load_deflection",
    "load_deflection",
    "ocvirk_table",
]

_COLUMNS = ("S_star", "eps0", "gamma0")


@dataclass(frozen=True, eq=False)
class LoadDeflectionTable:
    """Static load-deflection data: ``S*``, ``eps0`` and ``gamma0`` (rad) per row.

    CSV format (:meth:`to_csv`, :meth:`from_csv`): three comma-separated columns
    ``S_star,eps0,gamma0``, gamma0 in radians, one row per load; a header line naming the
    columns (in any order) is optional and lines starting with ``#`` are comments.

    Examples
    --------
    >>> t = ocvirk_table([0.2, 0.5, 0.8])
    >>> np.round(t.attitude, 4)        # pi sqrt(1 - eps^2) / (4 eps) = tan(attitude)
    array([1.3165, 0.9369, 0.5323])
    """

    S_star: np.ndarray
    eps0: np.ndarray
    gamma0: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        cols = [np.asarray(getattr(self, c), dtype=float).reshape(-1) for c in _COLUMNS]
        if len({c.size for c in cols}) != 1:
            sizes = [c.size for c in cols]
            raise ModelError(f"S_star, eps0, gamma0 need equal lengths, got {sizes}")
        for name, c in zip(_COLUMNS, cols, strict=True):
            if not np.all(np.isfinite(c)):
                raise ModelError(f"{name} must be finite, got {fmt(c)}")
            object.__setattr__(self, name, c)
        if np.any(cols[0] <= 0.0):
            raise ModelError(f"S_star must be > 0, got {fmt(cols[0])}")
        if np.any((cols[1] <= 0.0) | (cols[1] >= 1.0)):
            raise ModelError(f"eps0 must be in (0, 1), got {fmt(cols[1])}")

    @property
    def attitude(self) -> np.ndarray:
        """Angle from the load to the journal displacement, ``gamma0 + pi/2``, rad."""
        return self.gamma0 + 0.5 * math.pi

    @property
    def f1(self) -> np.ndarray:
        """``S* sin(gamma0)``: radial film force over F_eta (eq. 9a-b, see module notes)."""
        return self.S_star * np.sin(self.gamma0)

    @property
    def f2(self) -> np.ndarray:
        """``S* cos(gamma0)``: tangential film force over F_eta."""
        return self.S_star * np.cos(self.gamma0)

    def to_csv(self, path: str | Path) -> Path:
        """Write ``S_star,eps0,gamma0`` with a header; returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as fh:
            if self.source:
                fh.write(f"# {self.source}\n")
            w = csv.writer(fh)
            w.writerow(_COLUMNS)
            for row in zip(self.S_star, self.eps0, self.gamma0, strict=True):
                w.writerow([repr(float(v)) for v in row])
        return path

    @classmethod
    def from_csv(cls, path: str | Path) -> LoadDeflectionTable:
        """Read a table written by :meth:`to_csv` or by hand (see the class notes)."""
        path = Path(path)
        order = list(range(3))
        rows = []
        with path.open(newline="") as fh:
            lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
        for k, rec in enumerate(csv.reader(lines)):
            cells = [c.strip() for c in rec]
            if k == 0 and not _numeric(cells[0]):
                if sorted(cells) != sorted(_COLUMNS):
                    raise ModelError(f"{path}: header must name {', '.join(_COLUMNS)}, got {cells}")
                order = [cells.index(c) for c in _COLUMNS]
                continue
            if len(cells) != 3:
                raise ModelError(f"{path}: row {k + 1} must have 3 columns, got {rec}")
            try:
                rows.append([float(cells[i]) for i in order])
            except ValueError:
                raise ModelError(f"{path}: row {k + 1} is not numeric: {rec}") from None
        if not rows:
            raise ModelError(f"{path}: no data rows")
        a = np.array(rows)
        return cls(a[:, 0], a[:, 1], a[:, 2], source=str(path))


def _numeric(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def ocvirk_table(eps) -> LoadDeflectionTable:
    """Closed-form short cylindrical bearing (Ocvirk) load-deflection table.

    ``S* = eps sqrt(pi^2 (1 - eps^2) + 16 eps^2) / (2 (1 - eps^2)^2)`` and
    ``tan(attitude) = pi sqrt(1 - eps^2) / (4 eps)``, ``gamma0 = attitude - pi/2``.
    """
    e = np.asarray(eps, dtype=float).reshape(-1)
    s = e * np.sqrt(np.pi**2 * (1 - e**2) + 16 * e**2) / (2 * (1 - e**2) ** 2)
    att = np.arctan2(np.pi * np.sqrt(1 - e**2), 4 * e)
    return LoadDeflectionTable(s, e, att - 0.5 * math.pi, source="Ocvirk short bearing")


def load_deflection(
    bearing: FilmModel, eps, load_angle: float = -0.5 * math.pi, speed: float = 100.0
) -> LoadDeflectionTable:
    """Load-deflection table of a bearing's film model along a fixed load direction.

    For each eccentricity ratio the journal angle is solved (Brent's method on the film force
    component across the load line) so that the film force is exactly opposite to a load at
    ``load_angle`` (rad, from +Y; default -pi/2, gravity): a static equilibrium parametrised by
    eps instead of by the load.  Where the bore offers several such positions the one
    continuing the previous row is kept, the first row taking the smallest ``|attitude|``.
    ``S*`` does not depend on ``speed`` (the short-bearing force is proportional to it).  Any
    model with ``function``, ``clearance`` and ``F_eta`` works (a :class:`FittedBearing` too).

    Raises
    ------
    ModelError
        If no position at some eps carries a load in that direction (e.g. a pocket bore at
        small eps, where the dam force dominates).
    """
    e = np.asarray(eps, dtype=float).reshape(-1)
    if np.any((e <= 0.0) | (e >= 1.0)):
        raise ModelError(f"eps must be in (0, 1), got {fmt(e)}")
    load_angle = finite("load_angle", load_angle)
    speed = positive("speed", speed)
    up = np.array([-math.cos(load_angle), -math.sin(load_angle)])  # film force direction
    fn = bearing.function
    delta = bearing.clearance
    name = repr(getattr(bearing, "kind", type(bearing).__name__))

    def components(ecc, att):
        psi = load_angle + att
        F = fn(ecc * delta * math.cos(psi), ecc * delta * math.sin(psi), 0, 0, speed).full()
        F = F.reshape(2)
        return float(up[0] * F[1] - up[1] * F[0]), float(up @ F)

    grid = np.linspace(-math.pi, math.pi, 145)
    on_grid = fn.map(grid.size)
    S, G, prev = [], [], None
    f_eta = bearing.F_eta(speed)
    zeros = np.zeros(grid.size)
    for ecc in e:
        psi = load_angle + grid
        F = on_grid(ecc * delta * np.cos(psi), ecc * delta * np.sin(psi), zeros, zeros, speed)
        F = F.full()
        vals = np.column_stack([up[0] * F[1] - up[1] * F[0], up @ F])
        roots = []
        for k in range(grid.size - 1):
            c0, c1 = vals[k, 0], vals[k + 1, 0]
            if c0 == 0.0 or c0 * c1 < 0.0:
                a = brentq(
                    lambda t, ecc=ecc: components(ecc, t)[0],
                    grid[k],
                    grid[k + 1],
                    xtol=1e-15,
                    rtol=4 * np.finfo(float).eps,
                )
                along = components(ecc, a)[1]
                if along > 0.0:
                    roots.append((a, along))
        if not roots:
            raise ModelError(
                f"no journal position at eps={ecc:.4g} of {name} carries a load at "
                f"load_angle={load_angle:.4g} rad; choose larger eps"
            )
        if prev is None:
            a, along = min(roots, key=lambda r: abs(r[0]))
        else:
            a, along = min(roots, key=lambda r: abs(r[0] - prev))
        prev = a
        S.append(along / f_eta)
        G.append(a - 0.5 * math.pi)
    return LoadDeflectionTable(
        np.array(S), e, np.array(G), source=f"film model {name}, load_angle={load_angle}"
    )


@dataclass(frozen=True)
class FitResidual:
    """Residuals of the fit at the table points relative to the load: ``(fhat - f) / S*``."""

    f1_max: float
    f1_rms: float
    f2_max: float
    f2_rms: float


def _horner(c, x):
    out = c[-1]
    for a in c[-2::-1]:
        out = out * x + a
    return out


@dataclass(frozen=True, eq=False)
class LoadDeflectionFit:
    """Rational fits of eq. 11: ``f1 = sum alpha_k eps^k / sum beta_k eps^k``, ``f2`` with mu, nu.

    Coefficients are indexed by power; each denominator is normalised to ``beta_0 = nu_0 = 1``
    and has no root in ``eps_range``, the eccentricity range of the fitted table.  Where the
    4/4 fit has a pole in that range (a spurious pole-zero pair, typically) the denominator
    degree is lowered until it has none; ``denominator_degrees`` says what was used for f1 and
    f2 (the unused top coefficients are zero, so the form is still eq. 11).

    Examples
    --------
    >>> fit = fit_load_deflection(ocvirk_table(np.linspace(0.05, 0.95, 30)))
    >>> bool(abs(fit.f1(0.5) - (-2 * 0.25 / 0.75**2)) < 1e-9)   # f1 is exactly rational
    True
    """

    alpha: np.ndarray
    beta: np.ndarray
    mu: np.ndarray
    nu: np.ndarray
    eps_range: tuple[float, float]
    residual: FitResidual
    denominator_degrees: tuple[int, int]
    table: LoadDeflectionTable = field(repr=False)

    def f1(self, eps):
        """Fitted f1(eps) (numpy arrays, floats or CasADi expressions)."""
        return _horner(self.alpha, eps) / _horner(self.beta, eps)

    def f2(self, eps):
        """Fitted f2(eps)."""
        return _horner(self.mu, eps) / _horner(self.nu, eps)

    def to_csv(self, path: str | Path) -> Path:
        """Write the fitted table (see :meth:`LoadDeflectionTable.to_csv`)."""
        return self.table.to_csv(path)

    @classmethod
    def from_csv(cls, path: str | Path) -> LoadDeflectionFit:
        """Fit a table read from CSV."""
        return fit_load_deflection(LoadDeflectionTable.from_csv(path))


def _roots_in(den, lo, hi) -> bool:
    r = np.roots(den[::-1])
    real = r[np.abs(r.imag) <= 1e-9 * np.maximum(1.0, np.abs(r))].real
    if np.any((real >= lo - 1e-9) & (real <= hi + 1e-9)):
        return True
    d = _horner(den, np.linspace(lo, hi, 2001))
    return bool(np.any(d == 0.0) or np.any(np.sign(d) != np.sign(d[0])))


def _fit_one(x, f, scale, name, lo, hi):
    """Rational fit of f(x), residual relative to ``scale``; returns (num, den, max, rms, m).

    Tries denominator degree m = 4 first (eq. 11) and lowers it while the fit has a pole in
    [lo, hi] (typically a spurious pole-zero pair, a Froissart doublet, where the data need
    fewer parameters than 4/4 offers).
    """
    w = 1.0 / scale
    for m in (4, 3, 2):
        # Levy's linearisation: N - f (D - 1) = f, linear in (a0..a4, b1..bm)
        A = np.column_stack([x**k for k in range(5)] + [-f * x**k for k in range(1, m + 1)])
        p0, *_ = np.linalg.lstsq(A * w[:, None], f * w, rcond=None)

        def split(p, m=m):
            return p[:5], np.concatenate([[1.0], p[5:], np.zeros(4 - m)])

        def res(p, split=split):
            num, den = split(p)
            return (_horner(num, x) / _horner(den, x) - f) * w

        sol = least_squares(res, p0, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
        for p in (sol.x, p0):
            num, den = split(p)
            if np.all(np.isfinite(p)) and not _roots_in(den, lo, hi):
                r = res(p)
                return num, den, float(np.max(np.abs(r))), float(np.sqrt(np.mean(r**2))), m
    raise ModelError(
        f"every rational fit of {name} has a denominator root in the fitted range "
        f"eps in [{lo:.4g}, {hi:.4g}]; supply more rows or a narrower range"
    )


def fit_load_deflection(table) -> LoadDeflectionFit:
    """Fit eq. 11 to a load-deflection table.

    Parameters
    ----------
    table : LoadDeflectionTable, path, or array-like of shape (n, 3)
        Rows ``(S*, eps0, gamma0)`` (gamma0 in rad), at least 10; a path is read with
        :meth:`LoadDeflectionTable.from_csv`.

    Returns
    -------
    LoadDeflectionFit
        A linearised least-squares start (Levy: ``N - f D = 0`` with ``D(0) = 1``, rows
        weighted by ``1/S*``) refined by :func:`scipy.optimize.least_squares` on the residual
        relative to the load, ``(fhat - f)/S*``; ``residual`` reports its max and rms at the
        table points.  Relative to S* rather than to ``|f|`` because f1 or f2 may cross zero
        (a pocket bore's f2 does) while the load they are components of does not.

    Raises
    ------
    ModelError
        Too few rows, or no denominator degree 4, 3 or 2 without a root in the fitted range.
    """
    if isinstance(table, str | Path):
        table = LoadDeflectionTable.from_csv(table)
    elif not all(hasattr(table, c) for c in _COLUMNS):
        a = np.asarray(table, dtype=float)
        if a.ndim != 2 or a.shape[1] != 3:
            raise ModelError(f"table must have 3 columns S_star, eps0, gamma0, got {a.shape}")
        table = LoadDeflectionTable(a[:, 0], a[:, 1], a[:, 2])
    if table.eps0.size < 10:
        raise ModelError(
            f"table needs at least 10 rows for 9 fit parameters, got {table.eps0.size}"
        )
    x = table.eps0
    lo, hi = float(x.min()), float(x.max())
    a, b, r1max, r1rms, m1 = _fit_one(x, table.f1, table.S_star, "f1", lo, hi)
    m, n, r2max, r2rms, m2 = _fit_one(x, table.f2, table.S_star, "f2", lo, hi)
    return LoadDeflectionFit(
        alpha=a,
        beta=b,
        mu=m,
        nu=n,
        eps_range=(lo, hi),
        residual=FitResidual(r1max, r1rms, r2max, r2rms),
        denominator_degrees=(m1, m2),
        table=table,
    )
