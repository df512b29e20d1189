"""Shaft stations and the nodes on them: what the builder checks a component's station
against as it is added, and the assembly again when it places the component on a node."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .components import ShaftSpec

__all__ = ["STATION_TOL", "nearest_node_message", "shaft_stations"]

#: two stations closer than this (m) are one node
STATION_TOL = 1e-9


def shaft_stations(shafts: Sequence[ShaftSpec]) -> np.ndarray:
    """Sorted unique stations of all shafts (the shaft nodes), m."""
    if not shafts:
        return np.zeros(0)
    st = np.sort(np.concatenate([np.asarray(s.stations) for s in shafts]))
    keep = np.concatenate([[True], np.diff(st) > STATION_TOL])
    return st[keep]


def nearest_node_message(nodes: np.ndarray, x: float) -> str:
    """'no node there; nearest nodes at a and b m' for an error message."""
    if nodes.size == 0:
        return "there are no shaft nodes yet; add the shafts first"
    order = np.argsort(np.abs(nodes - x))[:2]
    near = " and ".join(f"{nodes[i]:g}" for i in sorted(order))
    return f"no shaft node there; the nearest nodes are at {near} m"
