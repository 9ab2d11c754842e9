"""Problems: the physics only, as TOML data files in `studies/problems/`, one per file.

A problem names its initial state, domain, gamma, boundaries, end time, analysis window
and its exact reference. Two kinds exist: `riemann` (left and right states, each given
by rho, v and p or e, and a jump position x0; exact reference: the Riemann solver) and
`density-wave` (a sinusoidal density advected at uniform v and p on a periodic domain;
exact reference: the translated initial profile). Unknown keys are rejected.
"""
from dataclasses import dataclass, field
import math
from pathlib import Path
import tomllib

import numpy as np

from reference import riemann
from studies.errors import InputError

CATALOG = Path(__file__).parent / "problems"
BOUNDARIES = ("transmissive", "reflective", "periodic")
_COMMON = {"name", "description", "kind", "gamma", "domain", "t_end", "window", "boundary", "source"}
_KEYS = {"riemann": _COMMON | {"x0", "left", "right"}, "density-wave": _COMMON | {"wave"}}
_WAVE_KEYS = {"rho0", "amplitude", "wavenumber", "v", "p"}


@dataclass(frozen=True)
class Problem:
    name: str
    kind: str
    gamma: float
    domain: tuple
    t_end: float
    window: tuple
    boundary: str
    description: str = ""
    source: str = ""
    x0: float = 0.0
    left: tuple = ()    # (rho, v, p)
    right: tuple = ()
    wave: dict = field(default_factory=dict)

    @property
    def reference(self):
        return "exact-riemann" if self.kind == "riemann" else "analytic"

    def initial(self, x):
        """Primitive (rho, v, p) at positions x, shape (3, len(x))."""
        x = np.asarray(x, dtype=np.float64)
        if self.kind == "riemann":
            left = np.array(self.left)[:, None]
            right = np.array(self.right)[:, None]
            return np.where(x[None, :] < self.x0, left, right)
        return self._wave(x, 0.0)

    def exact(self, x, t):
        """Exact rho, v, p, e at positions x and time t, as a dict of arrays."""
        x = np.asarray(x, dtype=np.float64)
        if self.kind == "riemann":
            return riemann.sample(x, t, self.left, self.right, self.gamma, self.x0)
        rho, v, p = self._wave(x, t)
        return {"rho": rho, "v": v, "p": p, "e": p / ((self.gamma - 1.0) * rho)}

    def _wave(self, x, t):
        w = self.wave
        length = self.domain[1] - self.domain[0]
        phase = 2.0 * math.pi * w["wavenumber"] * (x - self.domain[0] - w["v"] * t) / length
        rho = w["rho0"] * (1.0 + w["amplitude"] * np.sin(phase))
        return np.array([rho, np.full_like(x, w["v"]), np.full_like(x, w["p"])])


def _number(data, key, where, positive=False, nonneg=False):
    if key not in data:
        raise InputError(f"{where}{key}: missing")
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"{where}{key} = {value!r}: must be a finite number")
    if positive and not value > 0:
        raise InputError(f"{where}{key} = {value!r}: must be > 0")
    if nonneg and value < 0:
        raise InputError(f"{where}{key} = {value!r}: must be >= 0")
    return float(value)


def _interval(data, key):
    value = data.get(key)
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(q, (int, float)) and not isinstance(q, bool) for q in value)
            or not value[0] < value[1]):
        raise InputError(f"{key} = {value!r}: must be [a, b] with a < b")
    return float(value[0]), float(value[1])


def _state(data, side, gamma):
    if not isinstance(data, dict):
        raise InputError(f"{side}: missing table with rho, v and p or e")
    unknown = set(data) - {"rho", "v", "p", "e"}
    if unknown:
        raise InputError(f"{side}.{sorted(unknown)[0]}: unknown key")
    rho = _number(data, "rho", f"{side}.", positive=True)
    v = _number(data, "v", f"{side}.")
    if ("p" in data) == ("e" in data):
        raise InputError(f"{side}: give exactly one of p and e")
    if "p" in data:
        p = _number(data, "p", f"{side}.", positive=True)
    else:
        p = (gamma - 1.0) * rho * _number(data, "e", f"{side}.", positive=True)
    return rho, v, p


def parse(data, name="<problem>"):
    """Build a Problem from a dict (a parsed TOML file); raise InputError on bad input."""
    kind = data.get("kind")
    if kind not in _KEYS:
        raise InputError(f"kind = {kind!r}: must be one of {', '.join(_KEYS)}")
    unknown = set(data) - _KEYS[kind]
    if unknown:
        raise InputError(f"{sorted(unknown)[0]}: unknown key for a {kind} problem")
    gamma = _number(data, "gamma", "")
    if not gamma > 1.0:
        raise InputError(f"gamma = {gamma!r}: must be > 1")
    domain = _interval(data, "domain")
    window = _interval(data, "window")
    if window[0] < domain[0] or window[1] > domain[1]:
        raise InputError(f"window = {list(window)}: must lie inside domain = {list(domain)}")
    t_end = _number(data, "t_end", "", positive=True)
    boundary = data.get("boundary", "transmissive")
    if boundary not in BOUNDARIES:
        raise InputError(f"boundary = {boundary!r}: must be one of {', '.join(BOUNDARIES)}")
    common = dict(name=str(data.get("name", name)), kind=kind, gamma=gamma, domain=domain,
                  t_end=t_end, window=window, boundary=boundary,
                  description=str(data.get("description", "")), source=str(data.get("source", "")))
    if kind == "riemann":
        x0 = _number(data, "x0", "")
        if not domain[0] < x0 < domain[1]:
            raise InputError(f"x0 = {x0}: must lie inside domain = {list(domain)}")
        return Problem(x0=x0, left=_state(data.get("left"), "left", gamma),
                       right=_state(data.get("right"), "right", gamma), **common)
    wave = data.get("wave")
    if not isinstance(wave, dict):
        raise InputError("wave: missing table with rho0, amplitude, wavenumber, v, p")
    unknown = set(wave) - _WAVE_KEYS
    if unknown:
        raise InputError(f"wave.{sorted(unknown)[0]}: unknown key")
    if boundary != "periodic":
        raise InputError(f"boundary = {boundary!r}: a density-wave problem must be periodic")
    values = {k: _number(wave, k, "wave.") for k in _WAVE_KEYS}
    for k in ("rho0", "p", "wavenumber"):
        if not values[k] > 0:
            raise InputError(f"wave.{k} = {values[k]}: must be > 0")
    if not abs(values["amplitude"]) < 1.0:
        raise InputError(f"wave.amplitude = {values['amplitude']}: |amplitude| must be < 1")
    return Problem(wave=values, **common)


def names():
    return sorted(p.stem for p in CATALOG.glob("*.toml"))


def load(name_or_path):
    """A problem from the catalog by name, or from a TOML file path."""
    path = Path(name_or_path)
    if not path.suffix:
        path = CATALOG / f"{name_or_path}.toml"
        if not path.exists():
            raise InputError(f"problem = {name_or_path!r}: not in the catalog ({', '.join(names())})")
    elif not path.exists():
        raise InputError(f"problem = {str(path)!r}: no such file")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"problem file {path}: {err}") from None
    return parse(data, name=path.stem)
