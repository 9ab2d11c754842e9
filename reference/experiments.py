"""Measured series of the dam breaks (reference/data: each file's header names its
source, geometry, units and time scale). In 2D, in the dimensionless forms the papers
use: the surge front Z / L against T = t sqrt(2 g / L) (L the column's width), and the
wall pressure p / (rho g H) against T = t sqrt(g / H) (H the water height). In 3D,
SPHERIC test 2 (Kleefsman et al. 2005) in its own units: seconds, pascals, metres."""
from functools import lru_cache
from pathlib import Path

import numpy as np

DATA = Path(__file__).parent / "data"


def _table(name):
    """The file's rows as a structured array, its '#' header block skipped."""
    lines = [line for line in (DATA / name).read_text().splitlines() if line and not line.startswith("#")]
    return np.genfromtxt(lines, delimiter=",", names=True, dtype=None, encoding=None)


def surge_front():
    """{label: (T, Z / L)}: Koshizuka & Oka's experiment and MPS run, and Martin & Moyce's
    two column sizes (n^2 = 2, the same column shape)."""
    ko = _table("dambreak2d_koshizuka_oka_1996_surge_front.csv")
    mm = _table("dambreak2d_martin_moyce_1952_surge_front.csv")
    out = {"Koshizuka & Oka 1996": ko[ko["kind"] == "experiment"],
           "Koshizuka & Oka 1996 (MPS)": ko[ko["kind"] == "MPS_simulation"]}
    for size in np.unique(mm["a_in"]):
        out[f"Martin & Moyce 1952 (a = {size:g} in)"] = mm[mm["a_in"] == size]
    return {label: (np.asarray(d["T"], float), np.asarray(d[d.dtype.names[-1]], float)) for label, d in out.items()}


# Buchner's experiment on Marrone et al.'s time axis: the one series with P1 and P2 both
MEASURED = "Buchner 2002, experiment (Marrone's time axis)"
EXPERIMENTS = ("Koshizuka & Oka 1996", "Martin & Moyce 1952 (a = 1.125 in)", "Martin & Moyce 1952 (a = 2.25 in)")


# De Courcy et al.'s incompressible delta-SPH run of the same tank at H/400 (numerical),
# its four wall sensors (6, 30, 60 and 160 mm up) by the scene's probe at each height
DE_COURCY = "De Courcy 2024 incompressible delta-SPH, H/400"
DE_COURCY_SENSORS = {"D1": "P1", "D2": "P2", "D3": "P3", "P1": "P4"}


@lru_cache(maxsize=1)  # read by each probe's comparison: the files once a process
def wall_pressure():
    """{probe: {label: (T, p / (rho g H))}}: Buchner's experiment (P1 as PySPH digitised
    it, sorted by time; P1 and P2 on the common time axis of Marrone et al.), Marrone
    et al.'s delta-SPH runs at H / dx = 40, 80, 320, and De Courcy et al.'s at H / dx =
    400 at P1's height and three lower ones, D1-D3 (numerical)."""
    buchner = _table("dambreak2d_buchner2002_pressure_pysph.csv")
    order = np.argsort(buchner["T"], kind="stable")
    marrone = _table("dambreak2d_marrone2011_deltasph_pressure_trixi.csv")
    out = {"P1": {"Buchner 2002": (buchner["T"][order], buchner["p_over_rhogH"][order])}, "P2": {}}
    for probe in ("P1", "P2"):
        rows = marrone[marrone["probe"] == probe]
        out[probe][MEASURED] = (rows["T"], rows["p_exp_interp"])
        for k in (40, 80, 320):
            out[probe][f"Marrone 2011 delta-SPH, H/dx = {k}"] = (rows["T"], rows[f"p_h{k}"])
    decourcy = _table("dambreak2d_decourcy2024_pressure_trixi.csv")
    for probe, sensor in DE_COURCY_SENSORS.items():
        rows = decourcy[decourcy["probe"] == sensor]
        order = np.argsort(rows["T"], kind="stable")
        out.setdefault(probe, {})[DE_COURCY] = (rows["T"][order], rows["p_over_rhogH"][order])
    return out


KLEEFSMAN = "Kleefsman et al. 2005"


def spheric_test2():
    """{channel: (t in s, value)}: pressures P1..P8 (Pa, gauge) and water heights H1..H4
    (m) of SPHERIC test 2, every fourth sample of the ~1 kHz record."""
    rows = _table("dambreak3d_spheric_test2_kleefsman2005_exp.csv")
    return {name: (np.asarray(rows["t_s"], float), np.asarray(rows[name], float)) for name in rows.dtype.names[1:]}


def spheric_test2_peaks():
    """{channel: (t in s, value)} of each channel's largest sample in the full record
    (the subsampled series can miss a ~1 ms impact spike)."""
    rows = _table("dambreak3d_spheric_test2_kleefsman2005_peaks.csv")
    return {str(r["channel"]): (float(r["t_at_max_s"]), float(r["max_value"])) for r in rows}


def taylor_bar():
    """The copper Taylor shots: rows of dataset, U0_mps, Lf_over_L0 and Dfoot_over_D0
    (NaN where the paper gives none), Wilkins & Guinan's six and Johnson & Cook's three."""
    rows = _table("taylor_bar_copper_final_shape.csv")
    return [{"dataset": str(r["dataset"]), "speed": float(r["U0_mps"]), "length_ratio": float(r["Lf_over_L0"]),
             "foot_ratio": float(r["Dfoot_over_D0"]) if np.isfinite(r["Dfoot_over_D0"]) else np.nan}
            for r in rows]
