"""The blower of blower.toml built in Python, then run on finite-length (Reynolds) films.

Run it from the repository: ``python docs/own_machine/blower.py``.
"""

import numpy as np

import rotorcas as rc


def blower(film=rc.ShortBearing):
    """The rotor of blower.toml; ``film`` is the bearing model (ShortBearing or
    FiniteBearing), built with the same geometry."""
    r = rc.Rotor(material=rc.Material(E=2.11e11, rho=7810.0))
    r.shaft(np.round(np.linspace(0.0, 1.0, 11), 12), diameter=0.05)
    r.disk(0.5, mass=30.0, Ip=0.6, Id=0.3)      # the impeller
    r.disk(1.0, mass=8.0, Ip=0.08, Id=0.04)     # the pulley, overhung
    for x in (0.1, 0.9):
        r.bearing(x, film("cylindrical", length=0.03, diameter=0.05, clearance=60e-6,
                          viscosity=0.02))
    r.unbalance(0.5, me=2.4e-4)                  # G2.5 at 3000 rpm
    r.damping(beta=2e-6)
    return r


if __name__ == "__main__":
    speed = rc.rpm(3000.0)
    for film in (rc.ShortBearing, rc.FiniteBearing):
        rotor = blower(film)
        eq = rc.static(rotor, speed=speed)
        orbit = rc.periodic_orbit(rotor, equilibrium=eq)
        h = orbit.harmonics(0.5, 3)
        print(f"{film.__name__:>13}: journal eccentricity "
              + ", ".join(f"{b.eccentricity:.4f}" for b in eq.bearings)
              + f"; impeller 1X major semi-axis {1e6 * h.axes[0, 0]:.3g} um; "
              f"stable={orbit.stable}")
