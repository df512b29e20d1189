"""The identification result: estimates, error bars, identifiability, residuals, figures."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..results import Result
from .data import Measurements
from .unknowns import UnknownSet

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["Identifiability", "Identification", "analyse"]


@dataclass(frozen=True)
class Identifiability:
    """What the probes can tell apart, from the Fisher information F = J^T J (J: the
    sensitivities of the normalised residuals to the unknowns, columns equilibrated).

    Attributes
    ----------
    rank : int
        Numerical rank of F (singular values of the equilibrated J above ``rank_tol`` times
        the largest).
    n_unknowns : int
    condition : float
        Condition number of the equilibrated F (inf when rank deficient).
    singular_values : ndarray
        Of the equilibrated J, descending (F's eigenvalues are their squares).
    not_identifiable : tuple of str
        The unknowns that take part in a direction the data cannot see.
    combinations : tuple of str
        Each such direction, as "+1 a [unit] -0.5 b [unit]": moving the unknowns along it
        leaves every prediction unchanged to first order.
    """

    rank: int
    n_unknowns: int
    condition: float
    singular_values: np.ndarray
    not_identifiable: tuple[str, ...]
    combinations: tuple[str, ...]

    @property
    def identifiable(self) -> bool:
        """Every unknown is determined by the data."""
        return self.rank == self.n_unknowns


@dataclass(frozen=True, repr=False)
class Identification(Result):
    """The answer of :func:`rotorcas.identify`.

    Attributes
    ----------
    names, units : tuple of str
        The unknowns (``parallel_y@0.03``, ...) and their units.
    estimates : ndarray
        Estimated values (NaN for an unknown the data cannot determine).
    standard_errors : ndarray
        From the Gauss-Newton covariance (J^T J)^-1 at the solution (NaN where not
        identifiable).  They assume the model is right (the residuals are the measurement
        noise of the stated sigma and nothing else): when :attr:`fit_ok` is False they
        understate the uncertainty, and :attr:`inflated_standard_errors` is the
        misfit-inflated alternative.
    covariance, correlation : ndarray (n, n)
        Of the estimates, on the same assumption.
    identifiability : Identifiability
    data : Measurements
    fitted : ndarray (n_rows,)
        Model value per data row: static displacement (real) or complex amplitude
        ``amplitude exp(i phase)``, m.
    residuals : ndarray (n_rows, 2)
        (fitted - measured) / sigma: the real and imaginary parts for harmonic rows; the
        static rows have 0 in the second column.
    chi2 : float
        Sum of squared normalised residuals at the solution.
    dof : int
        Degrees of freedom: residuals (1 per static row, 2 per harmonic row) minus the
        identified parameters (the rank of the Fisher information).
    p_value : float
        ``scipy.stats.chi2.sf(chi2, dof)``: the probability that a model which is right,
        with Gaussian noise of the stated sigma, fits at least this badly (NaN when
        ``dof`` = 0).
    misfit_p : float
        The threshold: ``p_value < misfit_p`` is a misfit (default 1e-3 in
        :func:`rotorcas.identify`).
    status : str
        Ipopt's return status of the kept start; ``runs`` lists every start.
    harmonics_used : int
        H of the orbit.
    constraint_violation : float
        Largest scaled residual of the static and orbit equations at the answer.
    time_s : float
        Wall time of the identification.
    at_bounds : tuple of str
        Unknowns that ended on one of their bounds (their standard errors describe the
        unconstrained curvature there, not a confidence interval).
    start_path : str
        How the iteration started: "direct" (the forward model converged at the start at
        every speed) or the staged start that replaced it (see :func:`rotorcas.identify`).

    Examples
    --------
    >>> import rotorcas as rc, pathlib
    >>> rotor = rc.load_problem(pathlib.Path(rc.__file__).parents[1] / "problems"
    ...                         / "sarkar2010.toml").rotor
    >>> data = rc.synthetic_measurements(rotor, [500.0], [(0.2205, 0.0), (0.2205, 1.5708)])
    >>> fit = rc.identify(rotor, data, unknowns=("unbalance",))
    >>> fit.names, fit.identifiability.identifiable
    (('unbalance_c@0.4745', 'unbalance_s@0.4745'), True)
    >>> sorted(fit.summary())[:3]
    ['at_bounds', 'chi2', 'combinations']
    >>> fit.fit_ok, fit.dof      # exact data: chi2 ~ 0 on 2 x 7 residuals - 2 unknowns
    (True, 12)
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    estimates: np.ndarray
    standard_errors: np.ndarray
    covariance: np.ndarray
    correlation: np.ndarray
    identifiability: Identifiability
    data: Measurements
    fitted: np.ndarray
    residuals: np.ndarray
    chi2: float
    dof: int
    status: str
    iterations: int
    runs: tuple[dict[str, Any], ...]
    harmonics_used: int
    constraint_violation: float
    time_s: float
    raw_estimates: np.ndarray = field(repr=False)
    unbalance_stations: tuple[float, ...] = ()
    at_bounds: tuple[str, ...] = ()
    p_value: float = float("nan")
    misfit_p: float = 1e-3
    start_path: str = "direct"

    # -- goodness of fit -----------------------------------------------------------------
    @property
    def fit_ok(self) -> bool | None:
        """False when the misfit is significant (``p_value < misfit_p``): the model cannot
        explain the data within their sigma (another rotor, a wrong model, sigma too
        small); None when there is no degree of freedom to judge by."""
        if not np.isfinite(self.p_value):
            return None
        return bool(self.p_value >= self.misfit_p)

    @property
    def reduced_chi2(self) -> float:
        """chi2 / dof (about 1 for a right model and right sigma; NaN when dof = 0)."""
        return float(self.chi2 / self.dof) if self.dof > 0 else float("nan")

    @property
    def inflated_standard_errors(self) -> np.ndarray:
        """Misfit-inflated standard errors: ``standard_errors * sqrt(max(chi2 / dof, 1))``.

        What the errors would be if the misfit were noise larger than the stated sigma by
        the same factor everywhere (the Birge ratio).  A misfit from a wrong model is not
        noise, so this is an indication of the scale, not a confidence interval; it never
        shrinks the model-right errors."""
        factor = np.sqrt(max(self.reduced_chi2, 1.0)) if self.dof > 0 else 1.0
        return self.standard_errors * factor

    @property
    def goodness(self) -> str:
        """The verdict on the fit in words (what the summary and the command print)."""
        if self.fit_ok is None:
            return (f"chi2 = {self.chi2:.4g} on 0 degrees of freedom: as many identified "
                    "parameters as residuals, so the fit cannot be judged")
        text = (f"chi2 = {self.chi2:.4g} on {self.dof} degrees of freedom "
                f"(chi2/dof = {self.reduced_chi2:.3g}), p = {self.p_value:.3g}")
        if self.fit_ok:
            return text + (": consistent with the model and the stated sigma "
                           f"(p >= {self.misfit_p:g})")
        return (text + f" < {self.misfit_p:g}: MISFIT, the model does not explain the data "
                "within their sigma (another rotor, a model error such as a clearance or an "
                "unbalance station, sigma too small, or a local minimum: try starts=); the "
                "standard errors assume the model is right and understate the uncertainty")

    # -- access --------------------------------------------------------------------------
    def value(self, name: str) -> float:
        """Estimate of one unknown by name."""
        return float(self.estimates[self._index(name)])

    def error(self, name: str) -> float:
        """Standard error of one unknown by name (assuming the model is right; see
        :attr:`fit_ok` and :attr:`inflated_standard_errors`)."""
        return float(self.standard_errors[self._index(name)])

    def _index(self, name: str) -> int:
        if name not in self.names:
            from ..errors import ModelError

            raise ModelError(f"{name!r} is not an unknown; they are " + ", ".join(self.names))
        return self.names.index(name)

    @property
    def unbalance(self) -> list[dict[str, float]]:
        """Per unbalance station: x_m, me_kg_m, phase_rad and their standard errors (delta
        method; NaN when not identifiable)."""
        out = []
        for x in self.unbalance_stations:
            i, k = self._index(f"unbalance_c@{x:g}"), self._index(f"unbalance_s@{x:g}")
            c, s = self.estimates[i], self.estimates[k]
            C = self.covariance[np.ix_([i, k], [i, k])]
            me = float(np.hypot(c, s))
            gm = np.array([c, s]) / me if me > 0 else np.full(2, np.nan)
            gp = np.array([-s, c]) / me**2 if me > 0 else np.full(2, np.nan)
            out.append({"x_m": x, "me_kg_m": me, "phase_rad": float(np.arctan2(s, c)),
                        "me_se_kg_m": float(np.sqrt(gm @ C @ gm)),
                        "phase_se_rad": float(np.sqrt(gp @ C @ gp))})
        return out

    @property
    def fitted_value(self) -> np.ndarray:
        """Fitted static value or amplitude per row, m."""
        return np.abs(self.fitted) * np.where(
            np.array([q == "static" for q in self.data.quantity]), np.sign(self.fitted.real), 1)

    @property
    def fitted_phase(self) -> np.ndarray:
        """Fitted phase per row, rad (0 for static rows)."""
        static = np.array([q == "static" for q in self.data.quantity])
        return np.where(static, 0.0, np.angle(self.fitted))

    # -- presentation ----------------------------------------------------------------------
    def __repr__(self) -> str:
        ident = self.identifiability
        shown = min(len(self.names), 6)
        parts = ", ".join(f"{n}={v:.4g}±{e:.2g} {u}" for n, v, e, u in
                          list(zip(self.names, self.estimates, self.standard_errors, self.units,
                                   strict=True))[:shown])
        if shown < len(self.names):
            parts += f", ... ({len(self.names) - shown} more)"
        fit = "" if self.fit_ok is not False else ", MISFIT"
        return (f"Identification({len(self.names)} unknowns, rank {ident.rank}, "
                f"chi2/dof={self.chi2 / max(self.dof, 1):.3g}, p={self.p_value:.2g}{fit}, "
                f"{self.status}: {parts})")

    def summary(self) -> dict[str, Any]:
        """JSON-serialisable summary (units in the key names)."""
        ident = self.identifiability

        def num(v: float) -> float | None:
            return float(v) if np.isfinite(v) else None

        return {
            "unknowns": [{"name": n, "unit": u, "estimate": num(v), "standard_error": num(e),
                          "standard_error_misfit_inflated": num(ei)}
                         for n, u, v, e, ei in zip(self.names, self.units, self.estimates,
                                                   self.standard_errors,
                                                   self.inflated_standard_errors, strict=True)],
            "standard_errors_note": self.standard_errors_note,
            "unbalance": [{k: num(v) for k, v in d.items()} for d in self.unbalance],
            "identifiable": ident.identifiable,
            "fisher_rank": ident.rank,
            "fisher_condition": num(ident.condition),
            "not_identifiable": list(ident.not_identifiable),
            "combinations": list(ident.combinations),
            "at_bounds": list(self.at_bounds),
            "chi2": float(self.chi2),
            "dof": int(self.dof),
            "p_value": num(self.p_value),
            "misfit_p": float(self.misfit_p),
            "fit_ok": self.fit_ok,
            "goodness_of_fit": self.goodness,
            "measurements": len(self.data),
            "max_abs_normalised_residual": float(np.abs(self.residuals).max()),
            "status": self.status,
            "iterations": self.iterations,
            "starts": len(self.runs),
            "harmonics_used": self.harmonics_used,
            "constraint_violation": float(self.constraint_violation),
            "time_s": float(self.time_s),
            "start_path": self.start_path,
        }

    @property
    def standard_errors_note(self) -> str:
        """What the standard errors mean, in words (with the misfit when there is one)."""
        note = ("standard errors from (J^T J)^-1: they assume the model is right and the "
                "residuals are Gaussian noise of the stated sigma")
        if self.fit_ok is False:
            note += (f"; the fit is poor (p = {self.p_value:.2g} < {self.misfit_p:g}), so "
                     "they understate the uncertainty: standard_error_misfit_inflated "
                     f"(x sqrt(chi2/dof) = x{np.sqrt(self.reduced_chi2):.3g}) rescales them as "
                     "if the misfit were noise, an indication, not a confidence interval")
        return note

    def table(self) -> dict[str, np.ndarray]:
        """The estimates table: column -> array (name, unit, estimate and standard error in
        that unit, then the correlation with each unknown)."""
        out: dict[str, np.ndarray] = {
            "name": np.array(self.names), "unit": np.array(self.units),
            "estimate": self.estimates, "standard_error": self.standard_errors}
        for i, n in enumerate(self.names):
            out[f"corr_{n}"] = self.correlation[:, i]
        return out

    def to_dataframe(self) -> Any:
        """The estimates table as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as exc:
            raise ImportError("Identification.to_dataframe needs pandas: pip install pandas; "
                              "table() and to_csv() work without it") from exc
        return pd.DataFrame(self.table())

    def to_csv(self, path: str | Path) -> Path:
        """Estimates, standard errors and correlations (10 significant digits); the
        residuals per measurement go to ``<stem>_residuals.csv`` beside it.  Both are
        written atomically (an interrupt never leaves half a file under the final name)."""
        from ..results import write_csv

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tab = self.table()
        write_csv(path, {k: np.asarray(v, dtype=object) for k, v in tab.items()})
        d = self.data
        res = np.asarray(self.residuals, dtype=float).reshape(len(d), 2)
        write_csv(path.with_name(path.stem + "_residuals.csv"), {
            "speed_rad_s": np.asarray(d.speed, dtype=float),
            "x_m": np.asarray(d.x, dtype=float),
            "angle_rad": np.asarray(d.angle, dtype=float),
            "quantity": np.asarray(d.quantity, dtype=object),
            "harmonic": np.asarray(d.harmonic, dtype=int),
            "measured_value_m": np.asarray(d.value, dtype=float),
            "measured_phase_rad": np.asarray(d.phase, dtype=float),
            "sigma_m": np.asarray(d.sigma, dtype=float),
            "fitted_value_m": np.asarray(self.fitted_value, dtype=float),
            "fitted_phase_rad": np.asarray(self.fitted_phase, dtype=float),
            "residual_re": res[:, 0], "residual_im": res[:, 1]})
        return path

    def plot(self, **kw: Any) -> dict[str, Figure]:
        """``{"spectra": ..., "static": ...}``: measured (markers with 1-sigma bars) against
        fitted amplitudes per speed and probe, and static readings against speed."""
        from matplotlib.figure import Figure

        d = self.data
        figs: dict[str, Figure] = {}
        harm = np.array([q == "harmonic" for q in d.quantity])
        probes = d.probes
        if harm.any():
            fig = Figure(figsize=kw.get("figsize", (4.0 * len(probes), 3.2)))
            axes = fig.subplots(1, len(probes), squeeze=False)[0]
            speeds = d.speeds
            width = 0.8 / max(len(speeds), 1)
            for ax, p in zip(axes, probes, strict=True):
                for k, w in enumerate(speeds):
                    m = harm & (d.speed == w) & (d.x == p.x) & (d.angle == p.angle)
                    h = d.harmonic[m] + (k - (len(speeds) - 1) / 2) * width
                    ax.errorbar(h, 1e6 * d.value[m], yerr=1e6 * d.sigma[m], fmt="o", ms=4,
                                label=f"measured {w:g} rad/s", color=f"C{k}")
                    ax.plot(h, 1e6 * self.fitted_value[m], "x", ms=7, color=f"C{k}",
                            label=f"fitted {w:g} rad/s")
                ax.set_yscale("log")
                ax.set_xticks(np.unique(d.harmonic[harm]))
                ax.set_xlabel("harmonic (kX)")
                ax.set_title(f"probe x={p.x:g} m, {np.degrees(p.angle):.0f} deg", fontsize=9)
            axes[0].set_ylabel("amplitude 0-pk, um")
            axes[0].legend(fontsize=7)
            fig.tight_layout()
            figs["spectra"] = fig
        if (~harm).any():
            fig = Figure(figsize=kw.get("figsize_static", (5.0, 3.5)))
            ax = fig.subplots()
            for k, p in enumerate(probes):
                m = ~harm & (d.x == p.x) & (d.angle == p.angle)
                if not m.any():
                    continue
                ax.errorbar(d.speed[m], 1e6 * d.value[m], yerr=1e6 * d.sigma[m], fmt="o",
                            color=f"C{k}", label=f"measured x={p.x:g}, "
                                                 f"{np.degrees(p.angle):.0f} deg")
                ax.plot(d.speed[m], 1e6 * self.fitted_value[m], "x--", color=f"C{k}",
                        label="fitted")
            ax.set_xlabel("speed, rad/s")
            ax.set_ylabel("static displacement, um")
            ax.legend(fontsize=7)
            fig.tight_layout()
            figs["static"] = fig
        return figs

    def save(self, directory: str | Path, **plot_kw: Any) -> list[Path]:
        """Write summary.json, identification.csv (+ residuals) and the figures (PNG;
        ``plot_kw`` goes to :meth:`plot`)."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        paths = [out / "identification_summary.json"]
        paths[0].write_text(json.dumps(self.summary(), indent=2))
        p = self.to_csv(out / "identification.csv")
        paths += [p, p.with_name(p.stem + "_residuals.csv")]
        for name, fig in self.plot(**plot_kw).items():
            f = out / f"identification_{name}.png"
            fig.savefig(f, dpi=110)
            paths.append(f)
        return paths


def _describe(v: np.ndarray, names: tuple[str, ...], units: tuple[str, ...]) -> str:
    big = np.abs(v).max()
    keep = np.flatnonzero(np.abs(v) > 1e-3 * big)
    v = v / v[keep[np.argmax(np.abs(v[keep]))]]
    return " ".join(f"{v[i]:+.4g} {names[i]} [{units[i]}]" for i in keep)


def analyse(unk: UnknownSet, data: Measurements, theta: np.ndarray, r: np.ndarray,
            J: np.ndarray, violation: float, info: dict[str, Any],
            runs: tuple[dict[str, Any], ...], rank_tol: float, H: int, time_s: float,
            misfit_p: float = 1e-3, start_path: str = "direct") -> Identification:
    """Estimates, covariance, identifiability and goodness of fit from the residuals ``r``
    and their exact sensitivities ``J`` (physical units) at the solution ``theta``."""
    from scipy.stats import chi2 as chi2_dist

    from .formulation import residual_map

    n = unk.size
    theta = np.asarray(theta, dtype=float).copy()
    col = np.linalg.norm(J, axis=0)
    col = np.where(col > 0, col, 1.0)
    Js = J / col
    _, sv, Vt = np.linalg.svd(Js, full_matrices=True)
    sv_full = np.zeros(n)
    sv_full[: sv.size] = sv
    rank = int(np.sum(sv_full > rank_tol * sv_full[0])) if sv_full[0] > 0 else 0
    cond = float((sv_full[0] / sv_full[-1]) ** 2) if sv_full[-1] > 0 else float("inf")
    null = Vt[rank:].T  # equilibrated coordinates
    participation = np.sum(null**2, axis=1)
    bad = participation > 1e-4
    combos = tuple(_describe(null[:, k] / col, unk.names, unk.units) for k in range(null.shape[1]))
    Vr = Vt[:rank].T
    cov = (Vr / sv_full[:rank] ** 2) @ Vr.T / np.outer(col, col)
    se = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(se, se)
    est = theta.copy()
    est[bad], se[bad] = np.nan, np.nan
    cov[bad, :], cov[:, bad] = np.nan, np.nan
    corr[bad, :], corr[:, bad] = np.nan, np.nan
    ident = Identifiability(rank=rank, n_unknowns=n, condition=cond, singular_values=sv_full,
                            not_identifiable=tuple(unk.names[i] for i in np.flatnonzero(bad)),
                            combinations=combos)
    fitted = np.zeros(len(data), dtype=complex)
    res = np.zeros((len(data), 2))
    for i, idx in enumerate(residual_map(data)):
        ri = r[idx]
        if data.quantity[i] == "static":
            res[i, 0] = ri[0]
            fitted[i] = data.value[i] + data.sigma[i] * ri[0]
        else:
            res[i] = ri
            fitted[i] = data.complex_value[i] + data.sigma[i] * (ri[0] + 1j * ri[1])
    chi2, dof = float(r @ r), int(r.size - rank)
    p_value = float(chi2_dist.sf(chi2, dof)) if dof > 0 else float("nan")
    return Identification(
        names=unk.names, units=unk.units, estimates=est, standard_errors=se, covariance=cov,
        correlation=corr, identifiability=ident, data=data, fitted=fitted, residuals=res,
        chi2=chi2, dof=dof, p_value=p_value, misfit_p=float(misfit_p),
        start_path=start_path, status=str(info["status"]),
        iterations=int(info.get("iterations", -1)), runs=runs, harmonics_used=H,
        constraint_violation=violation, time_s=time_s, raw_estimates=theta,
        unbalance_stations=unk.unbalance_station,
        at_bounds=tuple(n for n, v, lo, hi in zip(unk.names, theta, unk.lower, unk.upper,
                                                  strict=True) if v <= lo or v >= hi))
