"""The same rotor in rotorcas and ROSS 2.3: builders, and the stored ROSS reference numbers.

Run ``python benchmarks/ross_reference.py`` (with ``pip install ross-rotordynamics==2.3.0
"plotly<6"``) to regenerate tests/response/data/ross_unbalance.json, which
tests/response/test_against_others.py compares with rotorcas (no ROSS needed there).

Conventions matched: ROSS's lateral axes (x, y) are rotorcas's (Y, Z), its axial z is X, the
spin is about the axial axis from the first lateral axis towards the second in both; ROSS
applies an unbalance as me W^2 (e^{i phi}, -i e^{i phi}) on (x, y) with responses
Re(X e^{i W t}), exactly rotorcas's (Y, Z) force, so the complex amplitudes compare one to
one.  Timoshenko elements with Cowper's shear coefficient, rotary inertia and gyroscopic
matrices in both; bearings are linear 8-coefficient springs-dampers (ROSS BearingElement,
rotorcas ``rotor.spring``); ROSS's axial and torsional DOFs are uncoupled from bending.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "tests" / "response" / "data" / "ross_unbalance.json"


def spec(n_elements: int = 12) -> dict[str, Any]:
    """A stepped, partly hollow shaft on two anisotropic, cross-coupled, damped bearings,
    with two disks and an unbalance at each (different phases)."""
    L = 1.2
    x = np.linspace(0.0, L, n_elements + 1)
    k1, k2 = n_elements // 3, (2 * n_elements) // 3
    return {
        "material": {"E": 2.11e11, "rho": 7810.0, "nu": 0.3},
        "stations": x.tolist(),
        "od": [0.05 if i < n_elements // 2 else 0.06 for i in range(n_elements)],
        "id": [0.0 if i < n_elements // 2 else 0.02 for i in range(n_elements)],
        "disks": [{"node": k1, "m": 27.6, "Id": 0.16, "Ip": 0.31},
                  {"node": k2, "m": 12.0, "Id": 0.07, "Ip": 0.12}],
        "bearings": [{"node": 0, "kxx": 1.0e7, "kyy": 1.5e7, "kxy": 2.0e6, "kyx": -1.0e6,
                      "cxx": 1.0e3, "cyy": 1.2e3, "cxy": 50.0, "cyx": 50.0},
                     {"node": n_elements, "kxx": 1.2e7, "kyy": 1.8e7, "kxy": 0.0, "kyx": 0.0,
                      "cxx": 8.0e2, "cyy": 9.0e2, "cxy": 0.0, "cyx": 0.0}],
        "unbalances": [{"node": k1, "me": 1.0e-4, "phase": 0.0},
                       {"node": k2, "me": 5.0e-5, "phase": 1.2}],
    }


def rotorcas_rotor(s: dict[str, Any]) -> Any:
    """The rotor of ``spec`` in rotorcas."""
    import rotorcas as rc

    m = s["material"]
    rotor = rc.Rotor(material=rc.Material(E=m["E"], rho=m["rho"], nu=m["nu"]), beam="timoshenko")
    x = s["stations"]
    # consecutive elements of the same section as one shaft call
    start = 0
    for i in range(1, len(s["od"]) + 1):
        if i == len(s["od"]) or (s["od"][i], s["id"][i]) != (s["od"][start], s["id"][start]):
            rotor.shaft(x[start : i + 1], diameter=s["od"][start], inner_diameter=s["id"][start])
            start = i
    for d in s["disks"]:
        rotor.disk(x[d["node"]], mass=d["m"], Ip=d["Ip"], Id=d["Id"])
    for b in s["bearings"]:
        rotor.spring(x[b["node"]], kyy=b["kxx"], kzz=b["kyy"], kyz=b["kxy"], kzy=b["kyx"],
                     cyy=b["cxx"], czz=b["cyy"], cyz=b["cxy"], czy=b["cyx"])
    for u in s["unbalances"]:
        rotor.unbalance(x[u["node"]], me=u["me"], phase=u["phase"])
    return rotor


def ross_rotor(s: dict[str, Any]) -> Any:
    """The rotor of ``spec`` in ROSS 2.3."""
    import ross as rs

    m = s["material"]
    steel = rs.Material(name="steel_ref", rho=m["rho"], E=m["E"], Poisson=m["nu"])
    x = np.asarray(s["stations"])
    shafts = [rs.ShaftElement(L=float(x[i + 1] - x[i]), idl=s["id"][i], odl=s["od"][i],
                              material=steel, shear_effects=True, rotary_inertia=True,
                              gyroscopic=True, shear_method_calc="cowper")
              for i in range(len(s["od"]))]
    disks = [rs.DiskElement(n=d["node"], m=d["m"], Id=d["Id"], Ip=d["Ip"]) for d in s["disks"]]
    brgs = [rs.BearingElement(n=b["node"], kxx=b["kxx"], kyy=b["kyy"], kxy=b["kxy"],
                              kyx=b["kyx"], cxx=b["cxx"], cyy=b["cyy"], cxy=b["cxy"],
                              cyx=b["cyx"]) for b in s["bearings"]]
    return rs.Rotor(shafts, disks, brgs)


def ross_response(rotor: Any, s: dict[str, Any], speeds: np.ndarray) -> Any:
    """ROSS's run_unbalance_response for the unbalances of ``spec``."""
    u = s["unbalances"]
    return rotor.run_unbalance_response([d["node"] for d in u], [d["me"] for d in u],
                                        [d["phase"] for d in u], frequency=speeds)


def main() -> None:
    s = spec(12)
    speeds = np.linspace(20.0, 2000.0, 34)
    rotor = ross_rotor(s)
    resp = ross_response(rotor, s, speeds)
    nd = rotor.number_dof
    out = {"generated_by": "benchmarks/ross_reference.py", "ross_version": _ross_version(),
           "spec": s, "speeds_rad_s": speeds.tolist(), "nodes": {}}
    for node in range(len(s["stations"])):
        X = resp.forced_resp[nd * node]
        Y = resp.forced_resp[nd * node + 1]
        out["nodes"][str(node)] = {"x_re": X.real.tolist(), "x_im": X.imag.tolist(),
                                   "y_re": Y.real.tolist(), "y_im": Y.imag.tolist()}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(out, indent=1))
    sys.stdout.write(f"wrote {OUT}\n")


def _ross_version() -> str:
    import ross

    return str(getattr(ross, "__version__", "?"))


if __name__ == "__main__":
    main()
