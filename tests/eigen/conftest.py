"""Rotors and closed forms shared by the eigen tests, and the ROSS comparison rotor of
benchmarks/ross_reference.py, all through the ``helpers`` fixture."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import rotorcas as rc

E = 2.11e11


def tip_disk_rotor(L=0.3, D=0.02, m=5.0, Ip=0.04, Id=0.02):
    rotor = rc.Rotor(material=rc.Material(E=E, rho=1e-6, nu=0.3), beam="euler")
    rotor.shaft([0.0, L], diameter=D)
    rotor.support(0.0, "clamped")
    rotor.disk(L, mass=m, Ip=Ip, Id=Id)
    return rotor


def cross_coupled(q=1e5, stiff=True, k=3.6e6, c=100.0, m=10.0):
    """A disk on a spring-damper with cross-coupled stiffness q (a destabilising tangential
    force for forward whirl), a light stub, and optionally a very stiff, light part whose
    natural frequency is ~1e7 rad/s and whose |lambda| reaches ~5e13."""
    r = rc.Rotor(material=rc.Material(E=2.11e11, rho=1e-6, nu=0.3), beam="euler")
    r.shaft([0.0, 0.05], diameter=0.05)
    if stiff:
        r.shaft([0.05, 0.052, 0.054], diameter=0.03,
                material=rc.Material(E=2e15, rho=1e-2, nu=0.3))
    r.disk(0.0, mass=m, Ip=0.0, Id=0.0)
    r.spring(0.0, kyy=k, kzz=k, kyz=q, kzy=-q, cyy=c, czz=c, k_rot=1e4)
    return r


def closed_form(q, k=3.6e6, c=100.0, m=10.0):
    """Roots of m s^2 + c s + k +- i q = 0 (the forward and backward circular whirls)."""
    return np.concatenate([np.roots([m, c, k + 1j * q]), np.roots([m, c, k - 1j * q])])


@pytest.fixture(scope="session")
def helpers(ross_reference) -> SimpleNamespace:
    """``tip_disk_rotor()`` (a gyroscopic disk on a massless cantilever), ``cross_coupled(q,
    stiff)`` and its ``closed_form(q)``, and ``rotorcas_rotor(spec(n))`` (the ROSS comparison
    rotor on n elements)."""
    return SimpleNamespace(tip_disk_rotor=tip_disk_rotor, cross_coupled=cross_coupled,
                           closed_form=closed_form, spec=ross_reference.spec,
                           rotorcas_rotor=ross_reference.rotorcas_rotor)
