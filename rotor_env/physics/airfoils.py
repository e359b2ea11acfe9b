"""Airfoil tables in the C81 style (c_l, c_d, c_m against α and Mach) and their jitted lookup.

Size: about 650 lines, over the project's ~600: one data flow from the file to the kernel's lookup,
kept in one module on purpose. The file rules checked on load are what the lookup's wrapping and clamping
rely on (periodic ±180° rows, Mach range), and the jitted :func:`lookup` and the NumPy
:func:`lookup_numpy` must stay side by side to stay the same surface; a third of the lines are the
error messages that name the file, the field and the allowed range.

Data flow: ``data/airfoils/NAME.csv`` (or a user's own file, same format) ─► :func:`load_airfoil` ─►
:class:`AirfoilTable` (validated, read-only arrays) ─► :func:`pack_airfoils` (all airfoils of a rotor on
one uniform α grid and one Mach grid) ─► :class:`PackedAirfoils` (flat contiguous float64 arrays) ─►
:func:`lookup` / :func:`stall_onset` inside the numba kernels, or :func:`lookup_numpy` for the NumPy
reference simulator.

The file format (documented in ``data/airfoils/README.md`` and ``docs/airfoils.md``) is plain CSV with a
commented header::

    # name: naca0012
    # source: where the numbers come from (may be repeated, one line each)
    # mach: 0.0, 0.3, 0.5
    # alpha_crit_deg: 16.0, 15.25, 10.5          (static stall onset, positive α, one per Mach)
    # alpha_crit_neg_deg: -16.0, -15.25, -10.5   (optional; default −alpha_crit_deg)
    alpha_deg,cl_M0.00,cl_M0.30,cl_M0.50,cd_M0.00,cd_M0.30,cd_M0.50,cm_M0.00,cm_M0.30,cm_M0.50
    -180.0, ...

Rules (checked on load, every error names the file, the field and the allowed range):

* α_deg strictly increasing from exactly −180 to exactly +180, and the ±180° rows equal (the lookup wraps
  α, so a table must be periodic to be continuous);
* Mach strictly increasing within [0, 1.2]; one c_l, c_d and c_m column per Mach, in that order;
* every number finite; c_d ≥ 0; |c_l|, |c_m| ≤ 10;
* α_crit in (0, 90] deg and α_crit,neg in [−90, 0) deg, one per Mach.

Clamping (the same in :func:`lookup` and :func:`lookup_numpy`): α is wrapped to [−π, π); Mach below the
first or above the last Mach of the grid uses that first or last column (no extrapolation); the stall
onset is linear in Mach between grid values and held constant outside them.
c_m is about the quarter chord, positive nose-up.

Bad input: the Python-level functions raise :class:`~rotor_env.config.ConfigError` or ValueError naming
the field; the jitted kernels return NaN instead of raising (a raise path costs ~25 ns per call in the
caller's loop, see the performance notes below and docs/airfoils.md).

"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from ..config import ConfigError, _data_dir, check_integer, check_number, known_airfoils

__all__ = [
    "AirfoilTable",
    "PackedAirfoils",
    "load_airfoil",
    "write_airfoil",
    "pack_airfoils",
    "load_packed",
    "lookup",
    "stall_onset",
    "lookup_numpy",
    "stall_onset_numpy",
    "MACH_MAX",
]

#: Largest Mach number a table may list (transonic tables beyond M = 1.2 are outside this model).
MACH_MAX = 1.2
#: Bound on |c_l| and |c_m| in a table: a sanity check against unit or column mistakes, not physics.
_COEF_ABS_MAX = 10.0
#: Tolerance on the α end points (−180, 180) and on the equality of the ±180° rows.
_ALPHA_END_TOL_DEG = 1e-9
_PERIODIC_TOL = 1e-6
_AIRFOIL_DIR = "data/airfoils"
_KEYS = ("format", "name", "source", "mach", "alpha_crit_deg", "alpha_crit_neg_deg")


# ---------------------------------------------------------------------------------------------------
# One airfoil
# ---------------------------------------------------------------------------------------------------


def _frozen_array(x: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(x, dtype=np.float64).copy()
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class AirfoilTable:
    """Static section coefficients of one airfoil against angle of attack and Mach number.

    Attributes:
        name: table name (the file stem for shipped tables).
        source: where the numbers come from (free text, several lines allowed).
        alpha_deg: (n_alpha,) angle of attack, deg, strictly increasing from −180 to 180.
        mach: (n_mach,) Mach numbers, strictly increasing within [0, 1.2].
        cl: (n_mach, n_alpha) lift coefficient.
        cd: (n_mach, n_alpha) drag coefficient (≥ 0).
        cm: (n_mach, n_alpha) pitching-moment coefficient about the quarter chord, nose-up positive.
        alpha_crit_deg: (n_mach,) static stall onset at positive α, deg.
        alpha_crit_neg_deg: (n_mach,) static stall onset at negative α (a negative number), deg.

    Arrays are stored as read-only contiguous float64 copies; construction validates every field and
    raises :class:`~rotor_env.config.ConfigError` naming it.
    """

    name: str
    source: str
    alpha_deg: np.ndarray
    mach: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    alpha_crit_deg: np.ndarray
    alpha_crit_neg_deg: np.ndarray

    def __post_init__(self) -> None:
        where = f"airfoil {self.name!r}"
        if not isinstance(self.name, str) or not self.name.strip():
            raise ConfigError(f"{where}: name must be a non-empty string")
        if not isinstance(self.source, str) or not self.source.strip():
            raise ConfigError(f"{where}: source must be a non-empty string (say where the numbers come from)")
        for f in ("alpha_deg", "mach", "cl", "cd", "cm", "alpha_crit_deg", "alpha_crit_neg_deg"):
            try:
                arr = np.asarray(getattr(self, f), dtype=np.float64)
            except (TypeError, ValueError):
                raise ConfigError(f"{where}: {f} must be an array of numbers") from None
            object.__setattr__(self, f, _frozen_array(arr))
        _validate(self, where)

    @property
    def n_alpha(self) -> int:
        return int(self.alpha_deg.shape[0])

    @property
    def n_mach(self) -> int:
        return int(self.mach.shape[0])


def _check_mach(m: np.ndarray, where: str) -> None:
    dm = np.diff(m)
    if np.any(dm <= 0.0):
        i = int(np.flatnonzero(dm <= 0.0)[0]) + 1
        raise ConfigError(f"{where}: mach must be strictly increasing: mach[{i}] = {m[i]:g} <= "
                          f"mach[{i - 1}] = {m[i - 1]:g}")
    if m[0] < 0.0 or m[-1] > MACH_MAX:
        raise ConfigError(f"{where}: mach must lie within [0, {MACH_MAX:g}]; got {m[0]:g}..{m[-1]:g}")


def _validate(t: AirfoilTable, where: str) -> None:
    a, m = t.alpha_deg, t.mach
    if a.ndim != 1 or a.shape[0] < 3:
        raise ConfigError(f"{where}: alpha_deg must be 1-D with at least 3 values (got shape {a.shape})")
    if m.ndim != 1 or m.shape[0] < 1:
        raise ConfigError(f"{where}: mach must be 1-D with at least 1 value (got shape {m.shape})")
    for f, arr in (("alpha_deg", a), ("mach", m)):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise ConfigError(f"{where}: {f}[{bad[0]}] = {arr[bad[0]]!r} is not finite")
    d = np.diff(a)
    if np.any(d <= 0.0):
        i = int(np.flatnonzero(d <= 0.0)[0]) + 1
        raise ConfigError(f"{where}: alpha_deg must be strictly increasing: alpha_deg[{i}] = {a[i]:g} <= "
                          f"alpha_deg[{i - 1}] = {a[i - 1]:g}")
    if abs(a[0] + 180.0) > _ALPHA_END_TOL_DEG or abs(a[-1] - 180.0) > _ALPHA_END_TOL_DEG:
        raise ConfigError(f"{where}: alpha_deg must cover -180..180 exactly (first -180, last 180); got "
                          f"{a[0]:g}..{a[-1]:g}")
    _check_mach(m, where)
    shape = (m.shape[0], a.shape[0])
    for f in ("cl", "cd", "cm"):
        arr = getattr(t, f)
        if arr.shape != shape:
            raise ConfigError(f"{where}: {f} has shape {arr.shape}; it needs (n_mach, n_alpha) = {shape}")
        bad = np.argwhere(~np.isfinite(arr))
        if bad.size:
            j, i = bad[0]
            raise ConfigError(f"{where}: {f} at mach = {m[j]:g}, alpha_deg = {a[i]:g} is {float(arr[j, i])!r}; "
                              f"every coefficient must be finite")
        if f == "cd":
            bad = np.argwhere(arr < 0.0)
            lim = "must be >= 0"
        else:
            bad = np.argwhere(np.abs(arr) > _COEF_ABS_MAX)
            lim = f"must be within [-{_COEF_ABS_MAX:g}, {_COEF_ABS_MAX:g}]"
        if bad.size:
            j, i = bad[0]
            raise ConfigError(f"{where}: {f} at mach = {m[j]:g}, alpha_deg = {a[i]:g} is {arr[j, i]:g}; "
                              f"it {lim}")
        jump = np.abs(arr[:, -1] - arr[:, 0])
        if np.any(jump > _PERIODIC_TOL):
            j = int(np.argmax(jump))
            raise ConfigError(f"{where}: {f} is not periodic: at mach = {m[j]:g} it is {arr[j, 0]:g} at "
                              f"alpha_deg = -180 but {arr[j, -1]:g} at +180 (the rows must be equal, "
                              f"within {_PERIODIC_TOL:g})")
    for f, lo, hi, lo_open, hi_open in (("alpha_crit_deg", 0.0, 90.0, True, False),
                                         ("alpha_crit_neg_deg", -90.0, 0.0, False, True)):
        arr = getattr(t, f)
        if arr.shape != m.shape:
            raise ConfigError(f"{where}: {f} has {arr.size} values; it needs one per Mach number "
                              f"(n_mach = {m.shape[0]})")
        for j, v in enumerate(arr):
            check_number(f"{where}: {f}[{j}] (mach = {m[j]:g})", float(v), lo, hi, lo_open=lo_open, hi_open=hi_open,
                         unit="deg")


# ---------------------------------------------------------------------------------------------------
# Files
# ---------------------------------------------------------------------------------------------------


def _resolve(name_or_path: str | os.PathLike) -> Path:
    path = Path(name_or_path)
    if path.suffix or path.exists() or path.parent != Path("."):
        if not path.is_file():
            raise ConfigError(f"airfoil file {str(path)!r} does not exist")
        return path
    name = str(name_or_path)
    candidates = sorted(p for p in _data_dir(_AIRFOIL_DIR).glob(f"{name}.*")
                        if p.is_file() and p.name.split(".")[0] == name)
    if not candidates:
        raise ConfigError(f"unknown airfoil {name!r}; known airfoils: {sorted(known_airfoils())} "
                          f"(or give the path of an airfoil table file)")
    return candidates[0]


def _numbers(text: str, where: str, field_name: str) -> np.ndarray:
    parts = [s.strip() for s in text.replace(";", ",").split(",")]
    parts = [s for s in parts if s]
    if not parts:
        raise ConfigError(f"{where}: header field {field_name!r} is empty; it needs a comma-separated list "
                          f"of numbers")
    out = []
    for s in parts:
        try:
            out.append(float(s))
        except ValueError:
            raise ConfigError(f"{where}: header field {field_name!r}: {s!r} is not a number") from None
    return np.array(out)


def load_airfoil(name_or_path: str | os.PathLike) -> AirfoilTable:
    """Load a shipped airfoil table by name (``"naca0012"``) or a user's own table file by path.

    Both go through the same reader and validation. Raises :class:`~rotor_env.config.ConfigError`
    naming the file, the field and the allowed range on any invalid content, and listing the known
    airfoils when the name is unknown.
    """
    path = _resolve(name_or_path)
    where = f"airfoil file {str(path)!r}"
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{where}: cannot be read as UTF-8 text: {exc}") from None
    header: dict[str, list[str]] = {}
    column_line: tuple[int, str] | None = None
    rows: list[tuple[int, list[str]]] = []
    for lineno, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            body = line.lstrip("#").strip()
            key, sep, value = body.partition(":")
            key = key.strip().lower()
            if sep and key in _KEYS:
                if column_line is not None:
                    raise ConfigError(f"{where}: line {lineno}: header field {key!r} after the column row")
                header.setdefault(key, []).append(value.strip())
            continue
        if column_line is None:
            column_line = (lineno, line)
        else:
            rows.append((lineno, [s.strip() for s in line.split(",")]))
    for key in ("source", "mach", "alpha_crit_deg"):
        if key not in header:
            raise ConfigError(f"{where}: header field {key!r} is missing (a line '# {key}: ...')")
    for key in ("name", "mach", "alpha_crit_deg", "alpha_crit_neg_deg", "format"):
        if len(header.get(key, [])) > 1:
            raise ConfigError(f"{where}: header field {key!r} is given {len(header[key])} times; once only")
    name = header.get("name", [path.name.split(".")[0]])[0] or path.name.split(".")[0]
    source = "\n".join(header["source"])
    mach = _numbers(header["mach"][0], where, "mach")
    acrit = _numbers(header["alpha_crit_deg"][0], where, "alpha_crit_deg")
    acrit_neg = (_numbers(header["alpha_crit_neg_deg"][0], where, "alpha_crit_neg_deg")
                 if "alpha_crit_neg_deg" in header else -acrit)
    n_m = mach.size
    if column_line is None:
        raise ConfigError(f"{where}: the column row (alpha_deg,cl_M...,cd_M...,cm_M...) is missing")
    _check_mach(mach, where)
    _check_columns(column_line, mach, where)
    n_col = 1 + 3 * n_m
    if not rows:
        raise ConfigError(f"{where}: no data rows after the column row")
    data = np.empty((len(rows), n_col))
    for r, (lineno, vals) in enumerate(rows):
        if len(vals) != n_col:
            raise ConfigError(f"{where}: line {lineno} has {len(vals)} values; every row needs {n_col} "
                              f"(alpha_deg, then c_l, c_d and c_m for each of the {n_m} Mach numbers)")
        for c, s in enumerate(vals):
            try:
                data[r, c] = float(s)
            except ValueError:
                raise ConfigError(f"{where}: line {lineno}, column {_column_name(c, mach)}: {s!r} is not a "
                                  f"number") from None
    try:
        return AirfoilTable(name=name, source=source, alpha_deg=data[:, 0],
                            mach=mach, cl=data[:, 1:1 + n_m].T, cd=data[:, 1 + n_m:1 + 2 * n_m].T,
                            cm=data[:, 1 + 2 * n_m:].T, alpha_crit_deg=acrit, alpha_crit_neg_deg=acrit_neg)
    except ConfigError as exc:
        msg = str(exc).split(": ", 1)[-1]
        raise ConfigError(f"{where}: {msg}") from None


def _mach_label(m: float) -> str:
    return f"M{m:.2f}" if abs(round(m, 2) - m) < 1e-12 else f"M{m:.6g}"


def _column_name(c: int, mach: np.ndarray) -> str:
    n_m = mach.size
    if c == 0:
        return "alpha_deg"
    k, j = divmod(c - 1, n_m)
    return f"{('cl', 'cd', 'cm')[k]}_{_mach_label(mach[j])}"


def _check_columns(column_line: tuple[int, str], mach: np.ndarray, where: str) -> None:
    lineno, text = column_line
    names = [s.strip() for s in text.split(",")]
    n_col = 1 + 3 * mach.size
    if len(names) != n_col:
        raise ConfigError(f"{where}: line {lineno}: the column row has {len(names)} names; it needs {n_col} "
                          f"(alpha_deg, then cl_M.., cd_M.., cm_M.. for each of the {mach.size} Mach numbers "
                          f"of the 'mach' header field)")
    if names[0] != "alpha_deg":
        raise ConfigError(f"{where}: line {lineno}: the first column must be 'alpha_deg', got {names[0]!r}")
    for c in range(1, n_col):
        k, j = divmod(c - 1, mach.size)
        want = ("cl", "cd", "cm")[k]
        got = names[c]
        ok = got.startswith(want + "_M")
        if ok:
            try:
                ok = abs(float(got[len(want) + 2:]) - mach[j]) < 1e-9
            except ValueError:
                ok = False
        if not ok:
            raise ConfigError(f"{where}: line {lineno}: column {c + 1} is {got!r}; expected "
                              f"{_column_name(c, mach)!r} (columns: alpha_deg, all cl, all cd, all cm, "
                              f"Mach in the order of the 'mach' header field)")


def write_airfoil(table: AirfoilTable, path: str | os.PathLike, *, decimals: int = 6) -> Path:
    """Write ``table`` in the CSV format :func:`load_airfoil` reads; returns the path.

    Coefficients are written with ``decimals`` digits after the point (default 6: 5e-7 rounding).
    """
    check_integer("decimals", decimals, 1, 16)
    path = Path(path)
    mach_txt = ", ".join(f"{m:.6g}" for m in table.mach)
    lines = ["# rotor-sles airfoil table: static c_l, c_d, c_m (quarter chord) against alpha and Mach",
             "# format: rotor-sles-airfoil-csv 1",
             f"# name: {table.name}"]
    lines += [f"# source: {s}" if s else "# source:" for s in table.source.splitlines()]
    lines += [f"# mach: {mach_txt}",
              "# alpha_crit_deg: " + ", ".join(f"{v:.4f}" for v in table.alpha_crit_deg),
              "# alpha_crit_neg_deg: " + ", ".join(f"{v:.4f}" for v in table.alpha_crit_neg_deg)]
    cols = ["alpha_deg"] + [f"{k}_{_mach_label(m)}" for k in ("cl", "cd", "cm") for m in table.mach]
    lines.append(",".join(cols))
    fmt = f"{{:.{decimals}f}}"
    block = np.vstack([table.cl, table.cd, table.cm])  # (3 n_mach, n_alpha)
    zero = fmt.format(0.0)
    for i, a in enumerate(table.alpha_deg):
        vals = [fmt.format(v) for v in block[:, i]]
        vals = [zero if float(v) == 0.0 else v for v in vals]  # no "-0.000000"
        lines.append(f"{a:.10g}," + ",".join(vals))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


# ---------------------------------------------------------------------------------------------------
# Packing for numba
# ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class PackedAirfoils:
    """Several airfoils resampled onto one uniform α grid and one Mach grid (flat float64 arrays).

    Attributes:
        names: (n_af,) airfoil names; the index of a name is the ``i_af`` of :func:`lookup`.
        alpha_rad: (n_alpha,) uniform α grid from −π to π, rad.
        mach: (n_mach,) Mach grid (the sorted union of the tables' Mach numbers).
        coef: (n_af, 3, n_mach, n_alpha) c_l, c_d, c_m.
        alpha_crit_rad: (n_af, n_mach) static stall onset at positive α, rad.
        alpha_crit_neg_rad: (n_af, n_mach) static stall onset at negative α (negative), rad.
    """

    names: tuple[str, ...]
    alpha_rad: np.ndarray
    mach: np.ndarray
    coef: np.ndarray
    alpha_crit_rad: np.ndarray
    alpha_crit_neg_rad: np.ndarray
    sources: tuple[str, ...] = field(default=())

    def index(self, name: str) -> int:
        """The ``i_af`` of airfoil ``name``; raises ConfigError listing the packed names if absent."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ConfigError(f"airfoil {name!r} is not in this pack; packed: {list(self.names)}") from None

    @property
    def alpha_deg(self) -> np.ndarray:
        """(n_alpha,) the α grid in degrees."""
        return np.rad2deg(self.alpha_rad)


def _common_mach_grid(union: np.ndarray, max_nodes: int = 241) -> np.ndarray:
    """A uniform grid through every node of ``union`` if one with its finest spacing exists, else union.

    A single Mach number becomes two nodes (it and MACH_MAX, or 0 if it is MACH_MAX) holding the same
    values, so that the lookup always has a Mach cell: the result is independent of Mach, as it should be.
    """
    if union.size == 1:
        m = float(union[0])
        return np.array([m, MACH_MAX]) if m < MACH_MAX else np.array([0.0, m])
    if union.size < 3:
        return union
    step = float(np.min(np.diff(union)))
    k = (union - union[0]) / step
    n = int(round(k[-1])) + 1
    if n <= max_nodes and np.all(np.abs(k - np.round(k)) < 1e-7):
        grid = union[0] + step * np.arange(n)
        grid[np.round(k).astype(int)] = union  # the table nodes themselves, bit for bit
        return grid
    return union


def pack_airfoils(tables: Sequence[AirfoilTable], alpha_step_deg: float | None = None) -> PackedAirfoils:
    """Resample ``tables`` onto one uniform α grid and one Mach grid, for :func:`lookup`.

    α: uniform from −180° to 180°; the step defaults to the smallest α spacing found in the tables, at
    most 1° (rounded so that 360° is a whole number of steps). Mach: uniform with the smallest spacing of the
    union of the tables' Mach numbers when every one of them lies on it (the shipped tables: 0.05, 21
    columns from 0 to 1), otherwise the union itself (the lookup stays exact, a little slower).
    Resampling is linear in α and in Mach and clamps each table to its own Mach range, so where every
    node of a table lies on the common grids (the shipped tables: 0.5° multiples) the packed bilinear
    surface is exactly the table's own. Otherwise a ``UserWarning`` says which table is smoothed (by up
    to half a step in α).
    """
    tables = list(tables)
    if not tables:
        raise ValueError("pack_airfoils: tables must hold at least one AirfoilTable")
    for k, t in enumerate(tables):
        if not isinstance(t, AirfoilTable):
            raise TypeError(f"pack_airfoils: tables[{k}] is {type(t).__name__}, not an AirfoilTable")
    names = tuple(t.name for t in tables)
    if len(set(names)) != len(names):
        raise ValueError(f"pack_airfoils: airfoil names must be unique, got {list(names)}")
    if alpha_step_deg is None:
        alpha_step_deg = min([1.0] + [float(np.min(np.diff(t.alpha_deg))) for t in tables])
    check_number("alpha_step_deg", alpha_step_deg, 0.05, 10.0,
                 unit="deg (the default is the tables' finest α spacing, at most 1 deg)")
    n_steps = int(math.ceil(360.0 / alpha_step_deg - 1e-9))
    alpha_deg = np.linspace(-180.0, 180.0, n_steps + 1)
    step = 360.0 / n_steps
    mach = _common_mach_grid(np.unique(np.concatenate([t.mach for t in tables])))
    n_af, n_m, n_a = len(tables), mach.size, alpha_deg.size
    coef = np.empty((n_af, 3, n_m, n_a))
    acrit = np.empty((n_af, n_m))
    acrit_neg = np.empty((n_af, n_m))
    for k, t in enumerate(tables):
        on_grid = np.abs(t.alpha_deg / step - np.round(t.alpha_deg / step)) < 1e-7
        if not np.all(on_grid):
            bad = t.alpha_deg[~on_grid][0]
            warnings.warn(f"pack_airfoils: airfoil {t.name!r} has alpha nodes off the common {step:g} deg "
                          f"grid (first: {bad:g} deg); it is resampled linearly and slightly smoothed",
                          UserWarning, stacklevel=2)
        for c, arr in enumerate((t.cl, t.cd, t.cm)):
            on_alpha = np.array([np.interp(alpha_deg, t.alpha_deg, arr[j]) for j in range(t.n_mach)])
            for i in range(n_a):
                coef[k, c, :, i] = np.interp(mach, t.mach, on_alpha[:, i])
        acrit[k] = np.interp(mach, t.mach, t.alpha_crit_deg)
        acrit_neg[k] = np.interp(mach, t.mach, t.alpha_crit_neg_deg)
    return PackedAirfoils(names=names, alpha_rad=_frozen_array(np.deg2rad(alpha_deg)), mach=_frozen_array(mach),
                          coef=_frozen_array(coef), alpha_crit_rad=_frozen_array(np.deg2rad(acrit)),
                          alpha_crit_neg_rad=_frozen_array(np.deg2rad(acrit_neg)),
                          sources=tuple(t.source for t in tables))


def load_packed(names_or_paths: Sequence[str | os.PathLike],
                alpha_step_deg: float | None = None) -> PackedAirfoils:
    """:func:`load_airfoil` each entry (duplicates once, order kept) and :func:`pack_airfoils` them."""
    seen: list[str | os.PathLike] = []
    for n in names_or_paths:
        if n not in seen:
            seen.append(n)
    return pack_airfoils([load_airfoil(n) for n in seen], alpha_step_deg)


# ---------------------------------------------------------------------------------------------------
# Jitted lookup
# ---------------------------------------------------------------------------------------------------


# Performance notes (measured; docs/airfoils.md has the numbers). The kernels are ``inline="always"``
# so that numba inlines them into the caller's loop (a call that passes arrays costs tens of ns of
# argument copies and reference counting). They never raise: a raise path next to array reads defeats
# numba's reference-count pruning and costs ~25 ns per call in the caller's loop. Bad input gives NaN
# instead (never a finite wrong number, never an out-of-bounds read), which the simulator's divergence
# check reports; the Python-level API (load, pack, lookup_numpy) raises clear errors. Divisions use
# ``np.true_divide``: an inlined Python ``/`` takes the caller's error model and its zero-division
# check. The Mach cell is found in O(1) on the uniform Mach grid that pack_airfoils builds (a linear
# scan with unpredictable exits costs more than all the rest).
_TWO_PI = 2.0 * math.pi
_INV_TWO_PI = 1.0 / _TWO_PI


@njit(cache=True, inline="always")
def _cell(grid: np.ndarray, x: float) -> tuple[int, float]:
    """Cell index k and weight t ∈ [0, 1] of ``x`` on ``grid`` (≥ 2 nodes), x clamped to the grid ends.

    O(1) on a uniform grid (a guess from the mean spacing, then at most a step); still correct on a
    non-uniform one. ``t`` is 0 exactly at a node, so the node's values come back exactly. Kept free of
    branches around the arithmetic: with them, numba's reference-count pruning fails next to the
    callers' raise paths and each call pays ~20 ns of atomic reference counting.
    """
    n = grid.shape[0]
    lo = grid[0]
    hi = grid[n - 1]
    xc = min(max(x, lo), hi)
    k = min(max(int((xc - lo) * np.true_divide(n - 1.0, hi - lo)), 0), n - 2)
    while k > 0 and xc < grid[k]:
        k -= 1
    while k < n - 2 and xc >= grid[k + 1]:
        k += 1
    return k, np.true_divide(xc - grid[k], grid[k + 1] - grid[k])


@njit(cache=True, inline="always")
def lookup(coef: np.ndarray, alpha_rad_grid: np.ndarray, mach_grid: np.ndarray, i_af: int,
           alpha_rad: float, mach: float) -> tuple[float, float, float]:
    """(c_l, c_d, c_m) of airfoil ``i_af`` at ``alpha_rad`` (rad) and ``mach``, bilinear in α and Mach.

    ``coef`` (n_af, 3, n_mach, n_alpha), ``alpha_rad_grid`` (n_alpha,) and ``mach_grid`` (n_mach ≥ 2,)
    are :attr:`PackedAirfoils.coef`, ``.alpha_rad`` and ``.mach``; with the uniform grids of
    :func:`pack_airfoils` both cells are found in O(1). α is wrapped to [−π, π); Mach is clamped to the
    grid (no extrapolation). At grid nodes the table values are returned exactly.

    Bad input (non-finite α or Mach, ``i_af`` outside [0, n_af)) returns (nan, nan, nan): the kernel
    does not raise, see the performance notes above; :func:`lookup_numpy` raises instead.
    """
    # 0 for finite input, NaN otherwise: added to the results so that bad input can only give NaN
    guard = (alpha_rad - alpha_rad) + (mach - mach)
    k = min(max(i_af, 0), coef.shape[0] - 1)
    if k != i_af:
        guard = math.nan
    a = alpha_rad
    if not (-math.pi <= a < math.pi):
        a = alpha_rad - _TWO_PI * math.floor((alpha_rad + math.pi) * _INV_TWO_PI)  # wrap to [−π, π)
    i, ta = _cell(alpha_rad_grid, a)
    j, tm = _cell(mach_grid, mach)
    w00 = (1.0 - tm) * (1.0 - ta)
    w01 = (1.0 - tm) * ta
    w10 = tm * (1.0 - ta)
    w11 = tm * ta
    cl = (w00 * coef[k, 0, j, i] + w01 * coef[k, 0, j, i + 1]
          + w10 * coef[k, 0, j + 1, i] + w11 * coef[k, 0, j + 1, i + 1])
    cd = (w00 * coef[k, 1, j, i] + w01 * coef[k, 1, j, i + 1]
          + w10 * coef[k, 1, j + 1, i] + w11 * coef[k, 1, j + 1, i + 1])
    cm = (w00 * coef[k, 2, j, i] + w01 * coef[k, 2, j, i + 1]
          + w10 * coef[k, 2, j + 1, i] + w11 * coef[k, 2, j + 1, i + 1])
    return cl + guard, cd + guard, cm + guard


@njit(cache=True, inline="always")
def stall_onset(alpha_crit_rad: np.ndarray, mach_grid: np.ndarray, i_af: int, mach: float) -> float:
    """Static stall-onset angle α_crit(M) of airfoil ``i_af``, rad: linear in Mach, held outside the grid.

    Pass :attr:`PackedAirfoils.alpha_crit_rad` for the positive onset or ``.alpha_crit_neg_rad`` for the
    negative one. A non-finite Mach or an ``i_af`` outside [0, n_af) returns NaN (no raise, as
    :func:`lookup`); :func:`stall_onset_numpy` raises instead.
    """
    guard = mach - mach
    k = min(max(i_af, 0), alpha_crit_rad.shape[0] - 1)
    if k != i_af:
        guard = math.nan
    j, tm = _cell(mach_grid, mach)
    return (1.0 - tm) * alpha_crit_rad[k, j] + tm * alpha_crit_rad[k, j + 1] + guard


# ---------------------------------------------------------------------------------------------------
# NumPy reference (independent of the jitted code: np.interp and searchsorted)
# ---------------------------------------------------------------------------------------------------


def _check_i_af(packed: PackedAirfoils, i_af: int) -> None:
    n_af = packed.coef.shape[0]
    check_integer("i_af", i_af, 0, n_af, hi_open=True)


def _weights(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lower node index and weight of each x on a strictly increasing grid, x clamped to its ends."""
    xc = np.clip(x, grid[0], grid[-1])
    k = np.clip(np.searchsorted(grid, xc, side="right") - 1, 0, grid.size - 2)
    return k, (xc - grid[k]) / (grid[k + 1] - grid[k])


def lookup_numpy(packed: PackedAirfoils, i_af: int, alpha_rad: np.ndarray | float,
                 mach: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised (c_l, c_d, c_m) of airfoil ``i_af``: the NumPy twin of :func:`lookup`.

    ``alpha_rad`` (rad) and ``mach`` are broadcast together; the three returned arrays have their
    broadcast shape. Same wrapping, clamping and bilinear rule as :func:`lookup` (cells found by
    bisection here, O(1) there; the two agree to rounding). Raises ValueError on non-finite input or a
    bad ``i_af``.
    """
    _check_i_af(packed, i_af)
    a, m = np.broadcast_arrays(np.asarray(alpha_rad, dtype=np.float64), np.asarray(mach, dtype=np.float64))
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(m))):
        raise ValueError("lookup_numpy: alpha_rad and mach must be finite")
    aw = np.where((a >= -np.pi) & (a < np.pi), a, np.mod(a + np.pi, 2.0 * np.pi) - np.pi)
    i, ta = _weights(packed.alpha_rad, aw)
    j, tm = _weights(packed.mach, m)
    c = packed.coef[i_af]
    out = []
    for q in range(3):
        lo = (1.0 - ta) * c[q, j, i] + ta * c[q, j, i + 1]
        hi = (1.0 - ta) * c[q, j + 1, i] + ta * c[q, j + 1, i + 1]
        out.append((1.0 - tm) * lo + tm * hi)
    return out[0], out[1], out[2]


def stall_onset_numpy(packed: PackedAirfoils, i_af: int, mach: np.ndarray | float,
                      negative: bool = False) -> np.ndarray:
    """Vectorised α_crit(M) (or the negative onset with ``negative=True``) of airfoil ``i_af``, rad."""
    _check_i_af(packed, i_af)
    m = np.asarray(mach, dtype=np.float64)
    if not np.all(np.isfinite(m)):
        raise ValueError("stall_onset_numpy: mach must be finite")
    table = packed.alpha_crit_neg_rad if negative else packed.alpha_crit_rad
    return np.interp(m, packed.mach, table[i_af])  # np.interp holds the end values outside the grid
