"""The axial-groove bore of FiniteBearing: force, K and C against the independent solver
(reynolds_reference.py here, grooves as Dirichlet nodes), the supply pressure's limits, the
grid and the input checks.

Scaling as in test_finite_kc_reference.py: ``f = F / (eta Omega R L (R/c)^2)``,
``k = K c / (eta Omega R L (R/c)^2)``, ``c = C c / (eta R L (R/c)^2)``.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest

import rotorcas as rc

R, DELTA, ETA, SPEED = 0.01, 30e-6, 0.03, 500.0
WIDTH = math.radians(20.0)
LD = 0.5
SUPPLY = 2e5  # Pa: P_s = p_s c^2 / (eta Omega R^2) = 0.12 in the reference's scaling
# (eps, psi): the bore is not rotationally symmetric, so the journal goes several ways: the
# usual attitude under a downward load, below a land, towards a groove (psi = pi), and past
# the downstream edge of the +Y groove at high eccentricity
CASES = [(0.6, -1.0), (0.3, math.radians(-60.0)), (0.8, 0.3), (0.5, math.pi)]


def richardson(coarse, fine):
    return fine + (fine - coarse) / 3.0


def scale():
    return ETA * SPEED * R * (2 * R * LD) * (R / DELTA) ** 2


@cache
def groove_bearing(grid, supply, cavitation="gumbel"):
    return rc.FiniteBearing("axial-groove", length=2 * R * LD, diameter=2 * R, clearance=DELTA,
                            viscosity=ETA, grid=grid, cavitation=cavitation,
                            supply_pressure=supply)


def package(grid, supply, eps, psi):
    y, z = eps * DELTA * math.cos(psi), eps * DELTA * math.sin(psi)
    F, J = (m.full() for m in groove_bearing(grid, supply).jacobian_function(y, z, 0, 0, SPEED))
    s = scale()
    return np.r_[F.ravel() / s, -J[:, :2].ravel() * DELTA / s,
                 -J[:, 2:].ravel() * DELTA * SPEED / s]


def reference(reference_kc, grid, supply, eps, psi):
    ps = supply * DELTA**2 / (ETA * SPEED * R**2)
    r = reference_kc(LD, eps, psi, *grid, groove=(2, WIDTH, 0.0, ps))
    return np.r_[r["force"], r["K"].ravel(), r["C"].ravel()]


@pytest.mark.parametrize("supply", [0.0, SUPPLY])
def test_groove_film_agrees_with_the_reference_solver(reference_kc, supply):
    """Guembel film, force and the eight coefficients: the package (finite volumes, groove
    edges on cell faces) on 36x4, 72x8, 144x16 and the reference (finite differences, groove
    edges on nodes) on 72x8, 144x16, 288x32, each Richardson-extrapolated from its two finer
    grids.  They must agree within the sum of the two extrapolations' residuals (the change
    from the coarser pair's extrapolation, an upper estimate of its error): the largest entry
    difference relative to the norm of the reference's vector.

    Measured (p_s = 0; 0.2 MPa), the four cases in order: difference 3.7e-5, 1.2e-4, 6.3e-4,
    5.9e-5; 1.8e-4, 5.5e-5, 3.9e-3, 3.1e-4 against residual sums 1.1e-3, 4.1e-4, 7.1e-3,
    6.4e-4; 1.8e-3, 1.1e-3, 6.9e-3, 4.4e-3.  On a grid twice as fine for both (not run here)
    the differences fall to 1.7e-5 ... 1.4e-3, again within the residual sums.
    """
    for eps, psi in CASES:
        pk = [package((36 * f, 4 * f), supply, eps, psi) for f in (1, 2, 4)]
        rf = [reference(reference_kc, (36 * f, 4 * f), supply, eps, psi) for f in (2, 4, 8)]
        ep, er = richardson(pk[1], pk[2]), richardson(rf[1], rf[2])
        norm = np.linalg.norm(er)
        residual = (np.abs(ep - richardson(pk[0], pk[1])).max()
                    + np.abs(er - richardson(rf[0], rf[1])).max()) / norm
        assert np.abs(ep - er).max() / norm <= residual, (eps, psi)
        assert residual < 1e-2


@pytest.mark.parametrize("cavitation", ["gumbel", "reynolds"])
def test_supply_pressure_centre_and_load(cavitation):
    """The centred journal feels no net force whatever the supply pressure (the pressure field
    is symmetric under the half turn that swaps the grooves), and at an eccentric journal the
    supply pressure, pushing oil onto the lands, raises the film's load in that direction."""
    grid = (36, 4)
    p_scale = SUPPLY * R * 2 * R * LD  # the groove pressure times the projected area
    for supply in (0.0, SUPPLY, 4 * SUPPLY):
        F0 = groove_bearing(grid, supply, cavitation).force(0.0, 0.0, 0.0, 0.0, SPEED)
        np.testing.assert_allclose(F0, 0.0, atol=1e-12 * p_scale)
    # three grooves 120 deg apart: symmetric too
    three = rc.FiniteBearing("axial-groove", length=2 * R * LD, diameter=2 * R, clearance=DELTA,
                             viscosity=ETA, grid=(36, 4), cavitation=cavitation, grooves=3,
                             supply_pressure=SUPPLY)
    np.testing.assert_allclose(three.force(0, 0, 0, 0, SPEED), 0.0, atol=1e-12 * p_scale)
    y, z = 0.5 * DELTA * math.cos(-1.0), 0.5 * DELTA * math.sin(-1.0)
    loads = [np.linalg.norm(groove_bearing(grid, s, cavitation).force(y, z, 0, 0, SPEED))
             for s in (0.0, SUPPLY, 4 * SUPPLY)]
    assert loads[0] < loads[1] < loads[2]


def test_groove_pressure_is_the_supply_pressure():
    brg = groove_bearing((36, 4), SUPPLY, "reynolds")
    theta, _, p = brg.pressure(0.3 * DELTA, -0.4 * DELTA, 0.0, 0.0, SPEED)
    # cell centres within 10 deg of 0 or 180 deg
    inside = np.abs(np.remainder(theta + 0.5 * math.pi, math.pi) - 0.5 * math.pi) < WIDTH / 2
    assert inside.sum() == 4
    np.testing.assert_allclose(p[inside][:, 1:-1], SUPPLY, rtol=1e-12)
    np.testing.assert_array_equal(p[:, [0, -1]], 0.0)
    assert p.min() >= 0.0


def test_default_grid_fits_the_grooves():
    kw = dict(length=0.01, diameter=0.02, clearance=DELTA, viscosity=ETA)
    # 144 and its half 72 fit 20-deg grooves (the default film is extrapolated); the
    # Swift-Stieber default takes 180 on a grooved bore (extrapolated along x, graded),
    # which fits them as it is; the Elrod-Adams default moves from 48 to the next that
    # fits, 54
    assert rc.FiniteBearing("axial-groove", **kw).grid == (144, 12)
    assert rc.FiniteBearing("axial-groove", cavitation="reynolds", **kw).grid == (180, 8)
    moved = rc.FiniteBearing("axial-groove", groove_width=math.radians(25.0),
                             groove_start=math.radians(5.0), cavitation="reynolds", **kw)
    assert moved.grid == (216, 8)  # from 180 up: edges 25 and 180 deg apart on its faces
    assert rc.FiniteBearing("axial-groove", cavitation="elrod-adams", **kw).grid == (54, 8)
    odd = rc.FiniteBearing("axial-groove", groove_width=math.radians(25.0),
                           groove_start=math.radians(5.0), cavitation="elrod-adams", **kw)
    assert odd.grid == (72, 8)  # edges at -7.5, 17.5, 172.5, 197.5 deg: 5-deg cells
    with pytest.raises(rc.ModelError, match=r"grid n_theta=48 puts no cell face on the groove "
                                            r"edge .* choose n_theta so that 360 deg / n_theta"):
        rc.FiniteBearing("axial-groove", grid=(48, 8), **kw)


def test_groove_inputs_are_checked():
    kw = dict(length=0.01, diameter=0.02, clearance=DELTA, viscosity=ETA, grid=(36, 4))
    with pytest.raises(rc.ModelError, match=r"groove_width=.* must be in \(0, 2 pi / grooves\) "
                                            r"= \(0, 180 deg\) for grooves=2"):
        rc.FiniteBearing("axial-groove", groove_width=math.pi, **kw)
    with pytest.raises(rc.ModelError, match=r"groove_width=.* must be in \(0, 2 pi / grooves\)"):
        rc.FiniteBearing("axial-groove", groove_width=-0.1, **kw)
    with pytest.raises(rc.ModelError, match=r"supply_pressure=-1.* must be in \[0, 1e9\] Pa"):
        rc.FiniteBearing("axial-groove", supply_pressure=-1.0, **kw)
    with pytest.raises(rc.ModelError, match=r"grooves must be an integer in \[1, 36\]"):
        rc.FiniteBearing("axial-groove", grooves=0, **kw)
    with pytest.raises(rc.ModelError, match=r"grooves must be an integer"):
        rc.FiniteBearing("axial-groove", grooves=2.5, **kw)
    with pytest.raises(rc.ModelError, match=r"supply_pressure=.* applies to kind axial-groove, "
                                            r"not 'cylindrical'"):
        rc.FiniteBearing("cylindrical", supply_pressure=1e5, **kw)
    with pytest.raises(rc.ModelError, match=r"no short-bearing film.* use rc.FiniteBearing "
                                            r"\(model = \"finite\" in a problem file\)"):
        rc.ShortBearing("axial-groove", length=0.01, diameter=0.02, clearance=DELTA,
                        viscosity=ETA)
    with pytest.raises(rc.ModelError, match=r"supply_pressure must be finite"):
        rc.FiniteBearing("axial-groove", supply_pressure=float("inf"), **kw)
