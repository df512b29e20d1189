"""Mass-conserving cavitation: a rotor's transient with the Elrod-Adams film.

A 20 kg disk between a film bearing and a spring support at 500 rad/s.  The bearing has one
20-deg supply groove on top, fed at 1 bar; the journal sits below it, so the film is full from
the groove past the thinnest film and ruptures there, and the cavity carries its liquid round
to the groove.  ``cavitation="elrod-adams"`` marches that liquid cell by cell with the rotor
(``rc.simulate``, Newmark); ``cavitation="reynolds"`` (Swift-Stieber) is the same film with
``p >= 0`` and no liquid to track.

The figure shows, over the last revolution of a 5-revolution transient from the linear
start:

- the journal's orbit about its static position with both films: they agree (0.07 % in 1X
  here, where the film reforms only at the groove);
- the film at mid-length at the last instant, around the bore: the pressure of both films
  (Swift-Stieber's at its own run's last journal state) and the liquid fraction of
  the mass-conserving one (1 in the full film, falling through the cavity as the gap opens,
  refilled at the groove);
- the cavitated share of the film's area over the run.

Run ``python examples/elrod_adams_film.py`` to write ``examples/output/elrod_adams_film.png``.
``tests/examples/test_examples.py``, ``tests/dynamics/test_film_memory.py`` and
``benchmarks/bench_elrod_adams.py`` import :func:`rotor` from here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import rotorcas as rc

SPEED = 500.0  # rad/s
PERIOD = 2 * np.pi / SPEED
CLEARANCE = 30e-6
OUT = Path(__file__).resolve().parent / "output"


def rotor(cavitation: str = "elrod-adams") -> rc.Rotor:
    """The disk between the one-groove film bearing (x = 0) and a spring (x = 0.4 m).

    Both films on one grid, the Elrod-Adams default 54 x 8 (the Swift-Stieber default is
    finer, 144 x 8 extrapolated along x), Swift-Stieber's with its groove-edge nodes
    (``quadrature="edges"``), so that the figure compares the cavitation models alone."""
    film = {"grid": (54, 8), **({"quadrature": "edges"} if cavitation == "reynolds" else {})}
    r = rc.Rotor()
    r.shaft(np.linspace(0, 0.4, 5), diameter=0.02)
    r.disk(0.2, mass=20.0, Ip=0.02, Id=0.01)
    r.bearing(0.0, rc.FiniteBearing("axial-groove", length=0.01, diameter=0.02,
                                    clearance=CLEARANCE, viscosity=0.03, grooves=1,
                                    groove_width=np.radians(20), groove_start=np.pi / 2,
                                    supply_pressure=1e5, cavitation=cavitation, **film))
    r.spring(0.4, kyy=2e7, kzz=2e7, cyy=2000, czz=2000)
    r.unbalance(0.2, me=4e-4)
    return r


def run(revolutions: int = 5) -> dict[str, rc.Simulation]:
    """The transient with each film, T/64 steps from the linear start."""
    return {cav: rc.simulate(rotor(cav), speed=SPEED, t_end=revolutions * PERIOD,
                             dt=PERIOD / 64, nonlinearity="film", x0="linear")
            for cav in ("elrod-adams", "reynolds")}


def main(out_dir: Path = OUT) -> Path:
    import matplotlib.pyplot as plt

    sims = run()
    ea = sims["elrod-adams"]
    brg = ea.system.model.bearings[0][2]
    ss = sims["reynolds"].system.model.bearings[0][2]
    u0 = ea.system.journal_positions
    last = slice(-65, None)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)

    for cav, sim, style in (("Elrod-Adams", ea, "-"), ("Swift-Stieber", sims["reynolds"], "--")):
        u = sim.displacement(0.0)[last] * 1e6
        ax[0].plot(u[:, 0], u[:, 1], style, label=cav)
    ax[0].set_aspect("equal", adjustable="datalim")
    ax[0].set_xlabel("journal Y about its static position (um)")
    ax[0].set_ylabel("journal Z about its static position (um)")
    ax[0].set_title("orbit at the bearing, last revolution")
    ax[0].legend(loc="upper right")

    # the film along the transient's journal path, marched alone (what the run carried)
    film = brg.elrod_adams
    path = ea.displacement(0.0)
    march = film.march(ea.t, u0[0] + path[:, 0], u0[1] + path[:, 1], SPEED)
    deg = np.degrees(film.grid.centres) % 360.0
    order = np.argsort(deg)
    deg = deg[order]
    mid = -1  # the mid-plane node
    # Swift-Stieber's film is memoryless: its pressure at its own run's last journal state
    sim_ss = sims["reynolds"]
    y, z = sim_ss.system.journal_positions + sim_ss.displacement(0.0)[-1]
    vy, vz = sim_ss.velocity(0.0)[-1]
    _, _, p_ss = ss.pressure(y, z, vy, vz, SPEED)
    ax[1].axvspan(80.0, 100.0, color="0.9", label="supply groove")
    ax[1].plot(deg, march.pressure[-1][order, mid] / 1e6, label="pressure, Elrod-Adams")
    ax[1].plot(deg, p_ss[order, ss.grid[1] // 2] / 1e6, "--", label="pressure, Swift-Stieber")
    ax[1].set_xlim(0.0, 360.0)
    ax[1].set_xlabel("angle from +Y, direction of rotation (deg)")
    ax[1].set_ylabel("film pressure at mid-length (MPa)")
    ax[1].set_title("film at the last instant")
    twin = ax[1].twinx()
    twin.plot(deg, march.fraction[-1][order, mid], ":", color="k", label="liquid fraction")
    twin.set_ylim(0.0, 1.4)
    twin.set_ylabel("liquid fraction, Elrod-Adams")
    handles = ax[1].get_legend_handles_labels()
    more = twin.get_legend_handles_labels()
    ax[1].set_ylim(0.0, 1.4 * max(march.pressure[-1][:, mid].max(), p_ss.max()) / 1e6)
    ax[1].legend(handles[0] + more[0], handles[1] + more[1], loc="upper left", fontsize=8,
                 ncol=2)

    ax[2].plot(ea.t / PERIOD, ea.films.cavitated[:, 0] * 100.0)
    ax[2].set_xlabel("time (revolutions)")
    ax[2].set_ylabel("cavitated share of the film's cells (%)")
    ax[2].set_title("the cavity over the run")

    out_dir.mkdir(parents=True, exist_ok=True)
    path_png = out_dir / "elrod_adams_film.png"
    fig.savefig(path_png, dpi=110)
    plt.close(fig)
    return path_png


if __name__ == "__main__":
    print(main())
