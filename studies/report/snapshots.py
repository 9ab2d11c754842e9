"""Particle snapshots as a time series ParaView opens with moving particles: an XDMF
temporal collection (one HDF5 file with each frame's positions, a polyvertex cloud, and
fields; one XML file naming them), or a PVD collection of one VTU file a frame (vertex
cells, the fields and the velocity vector as point data). Written through temporary
files and renamed, so a crash leaves no half series.

XDMF is written with h5py rather than meshio: meshio's XDMF time-series writer keeps one
fixed geometry for all steps, and particles move."""
from pathlib import Path

import numpy as np

from sph.engine import pressure
from studies.io.atomic import replacing, replacing_folder


FIELDS = ("rho", "v", "p", "e", "m", "h")


def _frame_fields(frame, gamma, terms):
    fluid = frame["kind"] == 0
    return frame["pos"][:, fluid], {"rho": frame["rho"][fluid], "v": frame["vel"][0][fluid],
                                    "e": frame["e"][fluid], "p": pressure(frame, gamma, terms)[fluid],
                                    "m": frame["m"][fluid], "h": frame["h"][fluid]}


def write_xdmf(frames, problem, terms, out):
    """Write frames (engine states with a `t`) of a scene with these terms next to `out`
    as NAME.xdmf + NAME.h5."""
    import h5py

    out = Path(out)
    xdmf, h5 = out.with_suffix(".xdmf"), out.with_suffix(".h5")
    grids = []
    # the inner rename comes first: a reader never finds the new XML naming the old frames
    with replacing(xdmf) as tmp_xml, replacing(h5) as tmp_h5:
        with h5py.File(tmp_h5, "w") as f:
            for k, frame in enumerate(frames):
                pos, fields = _frame_fields(frame, problem.gamma, terms)
                n = pos.shape[1]
                points = np.zeros((n, 3))
                points[:, :pos.shape[0]] = pos.T
                f[f"f{k}/points"] = points
                f[f"f{k}/cells"] = np.arange(n, dtype=np.int64)
                attrs = []
                for name in FIELDS:
                    f[f"f{k}/{name}"] = fields[name]
                    attrs.append(
                        f'<Attribute Name="{name}" AttributeType="Scalar" Center="Node">'
                        f'<DataItem DataType="Float" Precision="8" Dimensions="{n}" Format="HDF">'
                        f'{h5.name}:/f{k}/{name}</DataItem></Attribute>')
                grids.append(
                    f'<Grid Name="particles"><Time Value="{frame["t"]:.17g}"/>'
                    f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}">'
                    f'<DataItem DataType="Int" Precision="8" Dimensions="{n}" Format="HDF">'
                    f'{h5.name}:/f{k}/cells</DataItem></Topology>'
                    f'<Geometry GeometryType="XYZ"><DataItem DataType="Float" Precision="8" '
                    f'Dimensions="{n} 3" Format="HDF">{h5.name}:/f{k}/points</DataItem></Geometry>'
                    + "".join(attrs) + "</Grid>")
        text = ('<?xml version="1.0"?>\n<Xdmf Version="3.0"><Domain>'
                '<Grid Name="TimeSeries" GridType="Collection" CollectionType="Temporal">\n'
                + "\n".join(grids) + "\n</Grid></Domain></Xdmf>\n")
        Path(tmp_xml).write_text(text)
    return xdmf


def write_pvd(frames, problem, terms, out):
    """Write frames as NAME.pvd beside `out`, naming NAME_frames/NNNN.vtu (meshio),
    each with its time; the folder is written whole, then renamed into place."""
    import meshio

    out = Path(out)
    pvd, folder = out.with_suffix(".pvd"), out.parent / f"{out.stem}_frames"
    entries = []
    with replacing(pvd) as tmp_pvd, replacing_folder(folder) as tmp_folder:
        for k, frame in enumerate(frames):
            pos, fields = _frame_fields(frame, problem.gamma, terms)
            n = pos.shape[1]
            points = np.zeros((n, 3))
            points[:, :pos.shape[0]] = pos.T
            velocity = np.zeros((n, 3))
            velocity[:, :pos.shape[0]] = frame["vel"][:, frame["kind"] == 0].T
            data = {name: fields[name] for name in FIELDS if name != "v"}
            data["velocity"] = velocity
            name = f"{k:04d}.vtu"
            meshio.write(Path(tmp_folder) / name,
                         meshio.Mesh(points, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data))
            entries.append(f'<DataSet timestep="{frame["t"]:.17g}" part="0" file="{folder.name}/{name}"/>')
        Path(tmp_pvd).write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">'
                                 '<Collection>\n' + "\n".join(entries) + "\n</Collection></VTKFile>\n")
    return pvd
