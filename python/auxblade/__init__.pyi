"""Type stubs of the auxblade package (docs/python.md)."""

import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """Bad input. ``diagnostics`` lists (file, line, col, message), line and
    col 1-based, 0 when there is no location."""

    diagnostics: List[Tuple[str, int, int, str]]

class Modes:
    """The modes of one solve, sorted by frequency (blade modes; artefact
    roots too with ``show_artefacts=True``)."""

    def __len__(self) -> int: ...
    @property
    def eigenvalues(self) -> npt.NDArray[np.complex128]:
        """s = Re + i·Im (1/s)."""
    @property
    def frequency_hz(self) -> npt.NDArray[np.float64]: ...
    @property
    def frequency_rad_s(self) -> npt.NDArray[np.float64]: ...
    @property
    def per_rev(self) -> npt.NDArray[np.float64]:
        """frequency / Ω; NaN at Ω = 0."""
    @property
    def damping_ratio(self) -> npt.NDArray[np.float64]:
        """−Re s / |s|."""
    @property
    def residual(self) -> npt.NDArray[np.float64]:
        """Relative residual on the unscaled pencil."""
    @property
    def dominant(self) -> List[str]:
        """``lag``, ``flap`` or ``torsion``: the family with most kinetic energy."""
    @property
    def kind(self) -> List[str]:
        """``blade`` or ``artefact``."""
    @property
    def stable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def fractions(self) -> npt.NDArray[np.float64]:
        """Kinetic-energy fractions, modes × 3 (lag, flap, torsion)."""
    @property
    def q(self) -> npt.NDArray[np.complex128]:
        """Eigenvectors q, modes × N, largest component 1."""
    @property
    def reactions(self) -> npt.NDArray[np.complex128]:
        """Lagrange multipliers λ (constraint reactions), modes × rows."""
    @property
    def method(self) -> str: ...
    def table(self) -> Dict[str, Any]:
        """The columns of ``auxblade modes --format csv`` as arrays (``error_estimate`` NaN)."""
    def to_pandas(self) -> Any:
        """``table()`` as a ``pandas.DataFrame`` (needs pandas)."""
    @property
    def warnings(self) -> List[str]: ...
    @property
    def rotor_speed_rpm(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]:
        """Plain Python types (lists, floats, complex), for JSON or pickling."""

class SweepResult(Dict[str, np.ndarray]):
    """A sweep's columns, named as the CLI's CSV columns."""

    points: int
    first_point: int
    warnings: List[str]
    coordinates_per_series: int
    worst_estimate: Optional[float]
    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame`` of the columns (needs pandas)."""

class Model:
    """A blade and its auxiliary conditions, assembled once."""

    def __new__(
        cls,
        blade: Union[str, os.PathLike[str], Mapping[str, Any], None] = ...,
        aux: Union[str, os.PathLike[str], None] = ...,
        *,
        ignore: Sequence[str] = ...,
        linearize: bool = ...,
        method: str = ...,
        show_artefacts: bool = ...,
        coordinates: Optional[int] = ...,
        bmodes_compat: bool = ...,
        component: Optional[str] = ...,
    ) -> "Model": ...
    @property
    def parameters(self) -> Dict[str, Optional[float]]:
        """Declared parameters and defaults, in the declared unit."""
    @property
    def parameter_units(self) -> Dict[str, Optional[str]]: ...
    @property
    def name(self) -> str: ...
    @property
    def n_coordinates(self) -> int: ...
    @property
    def blades(self) -> Optional[int]: ...
    @property
    def rotor_speed_rpm(self) -> float: ...
    @property
    def coordinate_names(self) -> List[str]: ...
    @property
    def multiplier_names(self) -> List[str]: ...
    @property
    def warnings(self) -> List[str]: ...
    def modes(self, **params: float) -> Modes:
        """Solve Eq. (28) with ``params`` (declared units; ``rotor_speed_rpm``)."""
    def error_estimates(self, **params: float) -> npt.NDArray[np.float64]:
        """|s − s_fine| / |s_fine| per listed mode (NaN: no estimate)."""
    def shapes(
        self,
        mode: int,
        points: int = ...,
        coordinates: Union[None, int, str] = ...,
        tol: Optional[float] = ...,
        normalize: str = ...,
        **params: float,
    ) -> Dict[str, Any]:
        """x and the complex v, w, phi, M_eta, M_zeta, M_x, dv_dx, dw_dx, d2v_dx2, d2w_dx2, dphi_dx of mode ``mode``
        (from 1), ``modal_mass`` and warnings; 51 points by default; ``coordinates`` per series or ``"auto"`` (modes 1 to
        ``mode`` within ``tol``); ``normalize`` ``"coordinate"``, ``"tip"``, ``"max"`` or ``"mass"``. For a rotor: x,
        ``blades`` (each blade's fields, scaled together), ``hub`` (each hub coordinate's complex value),
        ``reference_blade``, ``family``, ``modal_mass`` and warnings; ``coordinates`` per series only."""
    def elastodyn(
        self,
        coordinates: Union[None, int, str] = ...,
        tol: Optional[float] = ...,
        check: Union[None, str, os.PathLike] = ...,
        patch: Union[None, str, os.PathLike] = ...,
        **params: float,
    ) -> Dict[str, Any]:
        """ElastoDyn's BldFl1Sh, BldFl2Sh, BldEdgSh (a tower's TwFAM1Sh … TwSSM2Sh) as ``auxblade elastodyn`` fits
        them: ``shapes`` (name, mode, family, share, frequency_hz, coefficients c2..c6, rms, condition, implied_hz)
        and ``warnings``; with ``check=FILE``, ``check`` (per shape of the file: name, rms, rms_stations, fit_rms, implied_hz,
        frequency_hz, sum, coefficients); with ``patch=FILE``, that file's coefficient lines rewritten in place
        (replaced whole; a read-only file raises OSError) and ``patched``."""
    def sweep(
        self,
        grid: Mapping[str, Iterable[float]],
        track: bool = ...,
        threads: Optional[int] = ...,
        count: Optional[int] = ...,
        shard: Optional[Sequence[int]] = ...,
        coordinates: Union[None, int, str] = ...,
        tol: Optional[float] = ...,
        **params: float,
    ) -> SweepResult: ...
    def simulate(
        self,
        t_end: float,
        dt: Optional[float] = ...,
        probes: Union[str, Sequence[str]] = ...,
        rho_inf: float = ...,
        forcing_omega: Optional[float] = ...,
        mode: Optional[int] = ...,
        amplitude: Optional[float] = ...,
        q0: Optional[Sequence[float]] = ...,
        v0: Optional[Sequence[float]] = ...,
        every: int = ...,
        coordinates: Union[None, int, str] = ...,
        tol: Optional[float] = ...,
        **params: float,
    ) -> Dict[str, Any]:
        """t, the probes, q, v, lambda (steps × …), energy, dt, max_residual, warnings, units.
        Without ``dt``, the command line's default step (a note says which);
        ``amplitude`` defaults to 0.01, as ``--initial mode=K`` does."""
    def respond(
        self,
        omega: Optional[Sequence[float]] = ...,
        harmonics: Optional[Sequence[int]] = ...,
        probes: Union[str, Sequence[str]] = ...,
        coordinates: Union[None, int, str] = ...,
        tol: Optional[float] = ...,
        **params: float,
    ) -> Dict[str, Any]:
        """omega (and k), complex amplitudes per probe and per multiplier, q, lambda, warnings, units."""

def shard(grid: Mapping[str, Iterable[float]], i: int, n: int) -> Dict[str, List[float]]:
    """Shard i of n (from 0) of ``grid``, split on its outermost axis."""

def run_case(spec: Mapping[str, Any]) -> Dict[str, Any]:
    """One picklable case: plain types in, numpy arrays out."""

def merge(results: Sequence[Mapping[str, Any]]) -> SweepResult:
    """Shard results, in shard order, as one result with unique track ids."""
