"""Fixtures of the bearing tests."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def reference_kc(load_module) -> Callable[..., dict]:
    """``reference_kc(ld, eps, psi, n_theta, n_axial)``: K and C of the plain bearing by the
    independent solver of reynolds_reference.py (here), loaded by its path."""
    return load_module(HERE / "reynolds_reference.py").reference_kc
