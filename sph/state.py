"""The engine state: one record of named arrays that every body, phase and loop takes.

A field is declared once, in FIELDS, with its extent and whether the sort by cell carries
it; the record type, the list the sort permutes, the batch's per-case slices and the
code that moves carried values from slot to slot all follow from that table, so a new
field is one line here and one initial value in `engine.initial_state`.

Extents: "vector" (dim, N), "rows" ((k, N), k fixed by the scene's terms and 0 where it
has none of them, so that a gas or a liquid carries and sorts nothing for a solid: a
solid's symmetric 3 x 3 tensors, TENSOR rows in the component order XX, YY, ZZ, XY, XZ,
YZ, with elastic; its plastic strain, one row, with von-mises; its strain rate and
temperature rise, one row each, with johnson-cook; with total-lagrangian a particle's
reference position (dim rows), stress tensor (dim^2 rows) and, with quadratic-fit, its
fit's weights (10 rows); with renormalised-diffusion the density gradient (dim rows); the pair list,
sph.pairs.LIST_ROWS rows where the scene's terms allow one), "particle" (N,), "cell" (one per grid cell) and "case" (the
control, grid and parameter values of one scene: stacked one row a case in a batch).
Fields the sort does not carry are recomputed from the carried ones after it."""
from collections import namedtuple

FIELDS = (
    # name, extent, carried by the sort
    ("pid", "particle", True),
    ("pos", "vector", True),
    ("vel", "vector", True),
    ("acc", "vector", False),
    ("acc_old", "vector", True),
    ("m", "particle", True),
    ("h", "particle", True),
    ("rho", "particle", True),
    ("e", "particle", True),
    ("p", "particle", True),
    ("c", "particle", True),
    ("de", "particle", False),
    ("de_old", "particle", True),
    ("drho", "particle", False),
    ("drho_old", "particle", True),
    ("kind", "particle", True),
    ("keys", "particle", False),
    ("cell_start", "cell", False),
    ("cell_count", "cell", False),
    ("dt_i", "particle", False),
    ("grid_f", "case", False),
    ("grid_i", "case", False),
    ("ctl", "case", False),
    ("fail", "case", False),
    ("alpha", "particle", True),
    ("dalpha", "particle", False),
    ("dalpha_old", "particle", True),
    ("omega", "particle", False),
    ("code", "particle", False),
    ("par", "case", False),
    # a solid's deviatoric stress (elastic), its rates, its artificial stress and plastic strain
    ("S", "rows", True),
    ("dS", "rows", False),
    ("dS_old", "rows", True),
    ("R", "rows", True),
    ("eps_p", "rows", True),
    # johnson-cook: a solid's equivalent strain rate (from the forces) and temperature rise
    ("rate", "rows", False),
    ("heat", "rows", True),
    # total-lagrangian: each particle's reference position, and its P M^-1 from the
    # density pass (first Piola-Kirchhoff stress times the inverse moment matrix)
    ("ref", "rows", True),
    ("Q", "rows", False),
    # with quadratic-fit, the fit's weights B of each particle's reference neighbours
    ("fit", "rows", True),
    # renormalised-diffusion: each particle's renormalised density gradient, from the density pass
    ("grad_rho", "rows", False),
    # the density pass's list of each particle's neighbours for the forces (sph.pairs)
    ("nbr", "rows", False),
)
STATE = tuple(name for name, _, _ in FIELDS)
EXTENT = {name: extent for name, extent, _ in FIELDS}
PERMUTED = tuple(name for name, _, carried in FIELDS if carried)
PER_CASE = tuple(name for name in STATE if EXTENT[name] == "case")

State = namedtuple("State", STATE)

# ctl slots: the time-loop control values, on the device
T, DT, T_END, DONE, DT_MIN, STEPS, DT_FLOOR = range(7)
CTL_SIZE = 7
# fail slots: [code, step]; code = pid * 8 + field number (1-based in FAIL_FIELDS), NO_FAIL
# when none; an atomic min keeps the lowest particle id, so the report is deterministic
FAIL_FIELDS = ("rho", "e", "x", "v", "dt")
NO_FAIL = 2**62
DT_FAIL = FAIL_FIELDS.index("dt") + 1
# tensor components: a symmetric tensor's six, in 1D and 2D too (plane strain keeps ZZ)
XX, YY, ZZ, XY, XZ, YZ = range(6)
TENSOR = 6
FROZEN = 1  # kind of a particle that keeps its state (an open end's buffer)
HELD = 2    # kind of a particle held in place, its other fields moving (a solid's clamp)


def record(arrays):
    """A State from a mapping of field name to array."""
    return State(*[arrays[name] for name in STATE])


def _generate(name, params, lines, jit):
    """Compile a function generated from the field table: numba needs each field named
    in the source (a record's fields differ in type, so no loop can visit them)."""
    source = f"def {name}({params}):\n" + "\n".join("    " + line for line in lines) + "\n"
    scope = {"State": State}
    exec(compile(source, f"<sph.state.{name}>", "exec"), scope)
    return jit(scope[name])


def make_move(jit):
    """move(k, i, src, dst): slot k of dst's carried fields takes slot i of src's."""
    lines = []
    for name in PERMUTED:
        if EXTENT[name] in ("vector", "rows"):
            lines += [f"for d in range(src.{name}.shape[0]):", f"    dst.{name}[d, k] = src.{name}[d, i]"]
        else:
            lines.append(f"dst.{name}[k] = src.{name}[i]")
    return _generate("move", "k, i, src, dst", lines, jit)


def make_case_view(jit):
    """case_view(s, b, lo, hi, cl, ch): case b of a batch's concatenated record, its
    particles lo:hi, its cells cl:ch and row b of the per-case fields."""
    index = {"vector": "[:, lo:hi]", "rows": "[:, lo:hi]", "particle": "[lo:hi]", "cell": "[cl:ch]", "case": "[b]"}
    fields = ", ".join(f"s.{name}{index[EXTENT[name]]}" for name in STATE)
    return _generate("case_view", "s, b, lo, hi, cl, ch", [f"return State({fields})"], jit)
