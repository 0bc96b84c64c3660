"""auxblade: auxiliary conditions for rotor-blade dynamics, from Python.

The bindings run the Rust library's own ``Study`` (the code behind the
``auxblade`` command line): a blade and its conditions, assembled once,
then solved for complex modes (Eq. 28 of the paper), swept over parameter
grids, or driven in time and frequency.

>>> import numpy as np, auxblade
>>> m = auxblade.Model(aux="examples/constraints/delta3_hinge.aux")
>>> m.modes().frequency_hz[:3]                        # doctest: +SKIP
>>> r = m.sweep({"rotor_speed_rpm": np.linspace(0, 400, 41)})
>>> r.to_pandas().pivot(index="rotor_speed_rpm", columns="track", values="frequency_hz")  # doctest: +SKIP

Values of parameters are in their declared unit (degrees for
``param d3 = 30 deg``), as bare values on the command line are; the rotor
speed is ``rotor_speed_rpm``, in rpm. Bad input raises :class:`InputError`,
whose ``diagnostics`` are the command line's located messages.

For engines (Dask, Ray, multiprocessing): :func:`run_case` takes and gives
plain, picklable types; :func:`shard` splits a grid on its outermost axis
exactly as ``auxblade sweep --shard I/N`` does; :func:`merge` puts shard
results back together with unique track ids, as ``auxblade merge`` does.
"""

from __future__ import annotations

# Imported under private names (and the annotations' types for type
# checkers only, as strings): the public namespace is the API, `__all__`.
import functools as _functools
import json as _json
import os as _os
import typing as _typing
from collections import abc as _abc

import numpy as _np

from . import _auxblade
from ._auxblade import InputError, Modes

if _typing.TYPE_CHECKING:
    import os
    from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Union

del annotations  # the name the `__future__` import binds; the feature stays

__all__ = ["Model", "Modes", "SweepResult", "InputError", "run_case", "shard", "merge", "__version__"]
__version__ = _auxblade.__version__


def _is_path_like_word(text: str) -> bool:
    """Whether ``text`` can only be a file name: one word (no whitespace, no
    ``:`` or ``=``, not a ``#`` comment), which no statement of the
    conditions' grammar is."""
    return bool(text) and not text.startswith("#") and not any(c.isspace() or c in ":=" for c in text)


def _aux_source(aux: Union[str, os.PathLike, None]):
    """(name, text) of ``aux``: a path (an ``os.PathLike``, or a string naming
    an existing file, ending in ``.aux``, or of one word) is read; any other
    string is the conditions' text."""
    if aux is None:
        return None, None
    if isinstance(aux, _os.PathLike) or (
        isinstance(aux, str) and "\n" not in aux and (aux.endswith(".aux") or _os.path.isfile(aux) or _is_path_like_word(aux))
    ):
        path = _os.fspath(aux)
        try:
            with open(path, encoding="utf-8") as f:
                return path, f.read()
        except OSError as e:
            why = f"cannot read the conditions: {e.strerror}"
            if isinstance(aux, str) and not aux.endswith(".aux") and _is_path_like_word(aux):
                why += " (one word is taken as a file name: conditions' text has statements such as `at x = 0:`)"
            err = InputError(f"{path}: {why}")
            err.diagnostics = [(path, 0, 0, why)]
            raise err from None
    if isinstance(aux, str):
        return "<aux>", aux
    raise TypeError(f"aux: expected the conditions' text or a path, got {type(aux).__name__}")


def _probes(probes: Union[str, Iterable[str]]) -> list:
    """``probes`` as a list of probe strings: one string (``"w@x=L"``) or an
    iterable of them; anything else is a ``TypeError`` naming ``probes``."""
    if isinstance(probes, str):
        return [probes]
    if isinstance(probes, (bytes, bytearray, _abc.Mapping)) or not isinstance(probes, _abc.Iterable):
        raise TypeError(f'probes: expected a probe such as "w@x=L" or a list of them, got {type(probes).__name__}')
    out = list(probes)
    for p in out:
        if not isinstance(p, str):
            raise TypeError(f'probes: expected a probe such as "w@x=L" or a list of them, got {type(p).__name__} in the list')
    return out


class Model(_auxblade.Model):
    """A blade and its auxiliary conditions, assembled once.

    Parameters
    ----------
    blade:
        A blade file (auxblade TOML, BModes ``.bmi``, ElastoDyn main
        ``.dat``; told apart by content), a dict of the TOML blade format,
        or None for the paper's sample blade.
    aux:
        The conditions: their text, or a path (an ``os.PathLike``, or a
        string naming an existing file, ending in ``.aux``, or of one word:
        no whitespace, ``:`` or ``=``; a missing one is an
        :class:`InputError` saying so). May be None when the blade file
        implies root conditions (BModes ``hub_conn``, ElastoDyn's
        cantilever).
    ignore:
        Blade-file fields given but not modelled to drop with a warning
        (``precone``, ``ixy_tip``), as ``--ignore`` does.
    linearize:
        Replace nonlinear conditions and loads by their linearization at
        Q = 0 (needed for ``modes``, ``sweep`` and ``respond`` of a nonlinear
        file).
    method:
        ``auto``, ``pencil``, ``null-space`` or ``reduced``.
    show_artefacts:
        Also list the roots damped natural conditions add to Eq. (28).
    coordinates:
        Coordinates per series (overrides the blade file's).
    bmodes_compat:
        Read and model a BModes file as BModes itself does, as
        ``--bmodes-compat`` does: its tip-mass block with ``cm_axial`` as
        the transverse offset, ``cm_loc`` ignored, in the mass matrix only,
        and a blade whose tension centre is off its shear centre as BModes'
        linear beam (no T·e_A coupling); by default the fields are read as
        labelled and modelled in full. A warning says which reading was
        used.
    component:
        ``"blade"`` (the default) or ``"tower"``: the component to read
        from a file that holds several (a WindIO yaml, an ElastoDyn main
        file), as ``--component`` does.
    """

    def __new__(
        cls,
        blade: Union[str, os.PathLike, Mapping[str, Any], None] = None,
        aux: Union[str, os.PathLike, None] = None,
        *,
        ignore: Sequence[str] = (),
        linearize: bool = False,
        method: str = "auto",
        show_artefacts: bool = False,
        coordinates: Optional[int] = None,
        bmodes_compat: bool = False,
        component: Optional[str] = None,
    ):
        blade_path = blade_json = None
        if isinstance(blade, _abc.Mapping):
            blade_json = _blade_json(blade)
        elif blade is not None:
            blade_path = _os.fspath(blade)
        aux_name, aux_text = _aux_source(aux)
        args = (blade_path, blade_json, aux_name, aux_text, list(ignore), bool(linearize), str(method), bool(show_artefacts), coordinates, bool(bmodes_compat), component)
        obj = super().__new__(cls, *args)
        # What pickling needs to build the model again elsewhere: the
        # conditions' text itself, so no shared file system is needed (a
        # blade file is read again by path).
        obj._args = args
        return obj

    def __reduce__(self):
        return (_rebuild, (type(self), self._args))

    def __init__(self, *args: Any, **kwargs: Any) -> None:  # the work is done in __new__
        pass

    def __repr__(self) -> str:
        return f"<auxblade.Model {self.name!r}: N = {self.n_coordinates}, {self.rotor_speed_rpm:g} rpm, parameters {self.parameters}>"

    def sweep(
        self,
        grid: Mapping[str, Iterable[float]],
        track: bool = True,
        threads: Optional[int] = None,
        count: Optional[int] = None,
        shard: Optional[Sequence[int]] = None,
        coordinates: Union[None, int, str] = None,
        tol: Optional[float] = None,
        **params: float,
    ) -> "SweepResult":
        """Sweep ``grid`` (name → values, the first axis outermost, the last
        fastest; values in the declared unit, ``rotor_speed_rpm`` in rpm).
        Returns the columns of the CLI's CSV as numpy arrays. ``shard=(i, n)``
        solves shard i of n of the grid (see :func:`shard`), its points
        numbered as in the whole grid. ``count`` keeps the lowest modes per
        point (default: 12, as the CLI). ``coordinates`` (per series, or
        ``"auto"``: grow the series until the kept modes at the grid's
        corners and centre meet ``tol``, default 1e-4) as ``auxblade sweep
        --coordinates``; the result's ``coordinates_per_series`` and
        ``worst_estimate`` say what was reached. The GIL is released while it
        runs."""
        if shard is not None:
            shard = (int(shard[0]), int(shard[1]))
        g = {str(k): _np.asarray(v, dtype=float).ravel().tolist() for k, v in grid.items()}
        raw = super().sweep(g, track, threads, count, shard, coordinates, tol, **params)
        return SweepResult._from_raw(raw)

    def simulate(
        self,
        t_end: float,
        dt: Optional[float] = None,
        probes: Union[str, Iterable[str]] = (),
        rho_inf: float = 0.9,
        forcing_omega: Optional[float] = None,
        mode: Optional[int] = None,
        amplitude: Optional[float] = None,
        q0: Optional[Sequence[float]] = None,
        v0: Optional[Sequence[float]] = None,
        every: int = 1,
        coordinates: Union[None, int, str] = None,
        tol: Optional[float] = None,
        **params: float,
    ) -> Dict[str, Any]:
        """The generalized-α time response of ``auxblade simulate``: ``t``,
        one array per probe (``probes``: one probe such as ``"phi@x=L"`` or a
        list of them), ``q``, ``v``, ``lambda``, ``energy``, ``dt``,
        ``max_residual``, ``warnings`` and ``units`` (``{name: unit}`` of
        ``t``, each probe, ``q`` and ``lambda``). ``coordinates`` (per
        series, or ``"auto"``: grow the series until the run's band of modes
        meets ``tol``, default 1e-4) as ``auxblade simulate --coordinates``.
        Without ``dt``, the command line's
        default step (a note says which)."""
        return super().simulate(t_end, dt, _probes(probes), rho_inf, forcing_omega, mode, amplitude, q0, v0, every, coordinates, tol, **params)

    def respond(
        self,
        omega: Optional[Sequence[float]] = None,
        harmonics: Optional[Sequence[int]] = None,
        probes: Union[str, Iterable[str]] = (),
        coordinates: Union[None, int, str] = None,
        tol: Optional[float] = None,
        **params: float,
    ) -> Dict[str, Any]:
        """The steady harmonic response of ``auxblade respond``, at forcing
        frequencies ``omega`` (rad/s) or at ``harmonics`` of the rotor speed:
        ``omega`` (and ``k``), one complex array per probe (``probes``: one
        probe such as ``"w@x=L"`` or a list of them) and per multiplier,
        ``q``, ``lambda``, ``warnings`` and ``units`` (``{name: unit}`` of
        each probe and of ``lambda``). ``coordinates`` (per series, or
        ``"auto"``: grow the series until the band's modes and the response
        meet ``tol``, default 1e-4) as ``auxblade respond --coordinates``."""
        return super().respond(omega, harmonics, _probes(probes), coordinates, tol, **params)


def _rebuild(cls, args):
    obj = _auxblade.Model.__new__(cls, *args)
    obj._args = args
    return obj


def _blade_json(d: Mapping[str, Any]) -> str:
    """A blade dict as JSON, which the Rust side turns into the TOML blade
    format, so that the blade reader's own checks and messages apply."""
    return _json.dumps(d, default=_plain, allow_nan=False)


def _plain(x: Any) -> Any:
    if isinstance(x, _np.ndarray):
        return x.tolist()
    if isinstance(x, _np.generic):
        return x.item()
    raise TypeError(f"blade: {type(x).__name__} is not a number, string, list or table")


class SweepResult(dict):
    """The columns of a sweep, as the CLI's CSV has them: the varied axes
    (``NAME`` or ``NAME_deg``), ``point``, ``mode``, ``track`` (from 1; −1
    without tracking), ``eigenvalue_re``, ``eigenvalue_im``,
    ``frequency_rad_s``, ``frequency_hz``, ``per_rev`` (NaN at Ω = 0),
    ``damping_ratio``, ``dominant`` (``lag``/``flap``/``torsion``) and
    ``kind`` (``blade``/``artefact``). ``points`` is the number of grid
    points solved and ``first_point`` the global number of the first (0
    unless the result is a shard's)."""

    points: int = 0
    first_point: int = 0
    #: The warnings and notes of the sweep, as ``auxblade sweep`` prints
    #: them (``warning: …``, ``note: …``).
    warnings: list = []
    #: The coordinates per series the sweep ran at.
    coordinates_per_series: int = 0
    #: The worst error estimate of the kept modes at the grid's corners and
    #: centre (None where one is missing).
    worst_estimate: Optional[float] = None

    @classmethod
    def _from_raw(cls, raw: Dict[str, Any]) -> "SweepResult":
        points = raw.pop("__points__")
        first = raw.pop("__first_point__")
        warnings = raw.pop("__warnings__", [])
        per_series = raw.pop("__coordinates_per_series__", 0)
        worst = raw.pop("__worst_estimate__", None)
        # Name columns come as codes into their values.
        for name, values in raw.pop("__names__").items():
            raw[name] = _np.array(values)[raw[name]] if values else _np.array([], dtype=str)
        r = _sweep_result(raw, int(points), int(first))
        r.warnings = list(warnings)
        r.coordinates_per_series = int(per_series)
        r.worst_estimate = worst
        return r

    def __reduce__(self):
        return (_sweep_result, (dict(self), self.points, self.first_point, list(self.warnings), self.coordinates_per_series, self.worst_estimate))

    def to_pandas(self):
        """The columns as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(dict(self))

    def __repr__(self) -> str:
        return f"<auxblade.SweepResult: {self.points} points, {len(self.get('point', []))} rows, columns {list(self)}>"


def _sweep_result(
    d: Dict[str, Any], points: int, first_point: int = 0, warnings: Sequence[str] = (), per_series: int = 0, worst: Optional[float] = None
) -> SweepResult:
    r = SweepResult(d)
    r.points = points
    r.first_point = first_point
    r.warnings = list(warnings)
    r.coordinates_per_series = per_series
    r.worst_estimate = worst
    return r


def shard(grid: Mapping[str, Iterable[float]], i: int, n: int) -> Dict[str, list]:
    """Shard ``i`` of ``n`` (from 0) of ``grid``: the outermost (first) axis
    cut into ``n`` contiguous blocks whose sizes differ by at most one, the
    other axes whole, exactly as ``auxblade sweep --shard I/N`` splits. Every
    shard holds whole lines of the inner axes, so its tracking along them is
    complete."""
    items = [(str(k), _np.asarray(v, dtype=float).ravel().tolist()) for k, v in grid.items()]
    if not items:
        raise InputError("shard: the grid has no axes")
    start, end = _auxblade.shard_range(len(items[0][1]), int(i), int(n), items[0][0])
    out = {items[0][0]: items[0][1][start:end]}
    out.update(items[1:])
    return out


@_functools.lru_cache(maxsize=8)
def _cached_model(key: str) -> Model:
    spec = _json.loads(key)
    return Model(
        blade=spec.get("blade"),
        aux=spec.get("aux"),
        ignore=spec.get("ignore", ()),
        linearize=spec.get("linearize", False),
        method=spec.get("method", "auto"),
        show_artefacts=spec.get("show_artefacts", False),
        coordinates=spec.get("coordinates"),
        bmodes_compat=spec.get("bmodes_compat", False),
        component=spec.get("component"),
    )


_MODEL_KEYS = ("blade", "aux", "ignore", "linearize", "method", "show_artefacts", "coordinates", "bmodes_compat", "component")


def run_case(spec: Mapping[str, Any]) -> Dict[str, Any]:
    """Run one case given as plain types, for engines that ship work between
    processes (Dask, Ray, multiprocessing). ``spec`` holds the model
    (``blade``, ``aux``, and optionally ``ignore``, ``linearize``,
    ``method``, ``show_artefacts``, ``coordinates``, ``bmodes_compat``,
    ``component``), ``params`` (a dict of
    values), and either ``grid`` (a sweep; with ``track``, ``count``,
    ``threads``, and ``shard = [i, n]`` to solve shard i of n of it with
    global point numbers) or nothing (the modes).

    Returns a dict of numpy arrays: a sweep's columns (and ``points``), or the
    modes' ``eigenvalues``, ``frequency_hz``, ``damping_ratio``, ``dominant``,
    ``fractions``. The model is built once per process for repeated specs.
    """
    spec = dict(spec)
    key = _json.dumps({k: spec[k] for k in _MODEL_KEYS if k in spec}, sort_keys=True, default=_plain)
    m = _cached_model(key)
    params = dict(spec.get("params", {}))
    if "grid" not in spec:
        modes = m.modes(**params)
        return {
            "eigenvalues": modes.eigenvalues,
            "frequency_hz": modes.frequency_hz,
            "damping_ratio": modes.damping_ratio,
            "dominant": _np.array(modes.dominant),
            "fractions": modes.fractions,
        }
    grid = {str(k): _np.asarray(v, dtype=float).ravel().tolist() for k, v in spec["grid"].items()}
    sh = spec.get("shard")
    sh = None if sh is None else (int(sh[0]), int(sh[1]))
    raw = _auxblade.Model.sweep(m, grid, spec.get("track", True), spec.get("threads"), spec.get("count"), sh, **params)
    r = SweepResult._from_raw(raw)
    out = dict(r)
    out["points"] = r.points
    out["first_point"] = r.first_point
    return out


def merge(results: Sequence[Mapping[str, Any]]) -> SweepResult:
    """Concatenate shard results (of :func:`run_case` with ``shard``, or of
    ``Model.sweep`` on :func:`shard` grids), given in shard order, into one
    result in grid order, as ``auxblade merge`` does: points numbered on from
    one shard to the next, each shard's track ids moved past the previous
    shards' largest so that they are unique."""
    if not results:
        raise InputError("merge: no results")
    meta = ("points", "first_point")
    keys = [k for k in results[0] if k not in meta]
    out: Dict[str, list] = {k: [] for k in keys}
    next_point = 0
    for r in results:
        if [k for k in r if k not in meta] != keys:
            raise InputError("merge: the results have different columns (not shards of one sweep)")
        first = int(r["first_point"] if "first_point" in r else getattr(r, "first_point", 0))
        points = int(r["points"] if "points" in r else getattr(r, "points", 0))
        for k in keys:
            if k == "point":
                out[k].append(_np.asarray(r[k]) - first + next_point)
            elif k != "track":
                out[k].append(_np.asarray(r[k]))
        next_point += points
    # The track renumbering of `auxblade merge`, from the library.
    tracks = _auxblade.renumber_tracks([_np.asarray(r["track"], dtype=_np.int64).tolist() for r in results])
    out["track"] = [_np.asarray(t, dtype=_np.int64) for t in tracks]
    # Shards of one sweep ran at one series; their accuracy is the worst.
    series = {getattr(r, "coordinates_per_series", 0) for r in results}
    if len(series - {0}) > 1:
        raise InputError(f"merge: the results ran at different coordinates per series ({sorted(series - {0})}): not shards of one sweep")
    worst = [getattr(r, "worst_estimate", None) for r in results]
    worst_all = None if any(w is None for w in worst) else max(worst)
    warnings = [w for r in results for w in getattr(r, "warnings", [])]
    return _sweep_result({k: _np.concatenate(v) for k, v in out.items()}, next_point, 0, list(dict.fromkeys(warnings)), max(series), worst_all)
