"""Shared helpers of the command's tests."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest


def _without_tables(source: Path, tables: set[str], out: Path) -> Path:
    """``source`` with the listed top-level tables (and their keys) removed, written to
    ``out``."""
    keep, skip = [], False
    for line in source.read_text().splitlines():
        if line.startswith("["):
            skip = line.strip("[] ") in tables
        if not skip:
            keep.append(line)
    out.write_text("\n".join(keep) + "\n")
    return out


@pytest.fixture
def without_tables() -> Callable[[Path, set[str], Path], Path]:
    """``without_tables(source, tables, out)``: a problem file with some tables removed."""
    return _without_tables
