"""Allan-variance noise analysis of gyros and accelerometers: the Allan Studio engine.

The same numbers as the window and the ``allan-studio`` command line: the overlapping
Allan variance (and the other SP 1065 estimators) with the reliability of each point, the
five-term noise polynomial (Q N B K R) fitted by the log-domain multi-parameter
optimisation (MPO) or IEEE 952 least squares, the classic read-offs, spectra and record
planning. Files are read as the CLI reads them: text, raw binary and ROS bags.

Errors: an argument that is not understood raises ``ValueError``; a file that cannot be
read or analysed raises :class:`DataError` (an ``OSError``), whose message names the file
and the line, topic or column.
"""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathArg = Union[str, "os.PathLike[str]"]
Paths = Union[PathArg, Sequence[PathArg]]

class DataError(OSError):
    """A file that cannot be read or analysed (the engine's message: file, line, what).

    ``path`` is the file when the reader names one (else None); ``errno`` is set when the
    system refused (a missing file: ENOENT), with ``strerror`` the message.
    """

    path: Optional[str]

class AnalysisWarning(UserWarning):
    """A doubt about a result: a fit that misses its points, fewer points than terms,
    files read as increments because no ``input`` was given. What was read and done
    goes to the ``allan_studio`` logger (INFO)."""

class AllanCurve:
    """A variance curve: one point per averaging time tau = m dt.

    Units: with samples in a rate unit u/s (after ``scale``), ``avar`` is in (u/s)^2 and
    ``adev`` in u/s.
    """

    @property
    def tau(self) -> npt.NDArray[np.float64]:
        """Averaging times (s): tau = m dt (0.75 m dt for Theo1 and TheoBR, and TheoH's
        Theo part, as SP 1065 defines them)."""
    @property
    def m(self) -> npt.NDArray[np.uint64]:
        """Averaging factors m (samples per interval)."""
    @property
    def avar(self) -> npt.NDArray[np.float64]:
        """The variance sigma^2(tau). OAVAR (SP 1065 eq. 11 on the cumulative output x):
        sigma^2(tau) = sum_k (x[k+2m] - 2 x[k+m] + x[k])^2 / (2 tau^2 (L - 2m + 1))."""
    @property
    def adev(self) -> npt.NDArray[np.float64]:
        """The deviation sigma(tau) = sqrt(avar), in the rate unit."""
    @property
    def ci_low(self) -> npt.NDArray[np.float64]:
        """Lower end of the chi-squared interval of avar at level p = ``confidence``:
        avar * EDF / chi2_quantile((1 + p) / 2, EDF) (NaN where there is none)."""
    @property
    def ci_high(self) -> npt.NDArray[np.float64]:
        """Upper end: avar * EDF / chi2_quantile((1 - p) / 2, EDF) (NaN: none)."""
    @property
    def edf(self) -> npt.NDArray[np.float64]:
        """Equivalent degrees of freedom of each point (SP 1065 §5.3 for the noise type
        identified there; NaN where none was identified)."""
    @property
    def rel_error(self) -> npt.NDArray[np.float64]:
        """Relative error of the deviation: eq. (1), 1 / sqrt(2 (L/m - 1)), for the Allan
        family; 1 / sqrt(2 EDF) for the total and Theo estimators. The fit uses the points
        with rel_error <= max_error."""
    @property
    def terms_count(self) -> npt.NDArray[np.uint64]:
        """Terms summed at each point."""
    @property
    def alpha(self) -> npt.NDArray[np.float64]:
        """Noise type alpha (S_y ~ f^alpha) identified at each point (NaN: none)."""
    @property
    def dt(self) -> float:
        """Sample interval (s)."""
    @property
    def input(self) -> str:
        """What a sample was: 'rate', 'increments' or 'angle'."""
    @property
    def estimator(self) -> str: ...
    @property
    def confidence(self) -> Optional[float]:
        """Confidence level of the intervals (None: none computed)."""
    @property
    def taus(self) -> str:
        """The grid asked for."""
    @property
    def unit(self) -> Optional[str]:
        """Rate unit of the samples after ``scale``, when given."""
    @property
    def samples(self) -> int: ...
    @property
    def intervals(self) -> int:
        """Intervals L of the series (the samples; one fewer for an angle)."""
    def __len__(self) -> int: ...
    def model(
        self, fit: Dict[str, Any], tau: Optional[npt.ArrayLike] = None, terms: bool = False
    ) -> Union[npt.NDArray[np.float64], Dict[str, npt.NDArray[np.float64]]]:
        """The fitted model at ``tau`` (s; None: the curve's taus) as this curve's
        estimator sees it: each term times the estimator's response at tau (1 for the
        Allan variance; MVAR, TOTVAR, Theo1, ... differ), interpolated between the
        points. ``fit``: the dict ``fit()`` returns, or a dict of coefficients by letter.
        terms=True gives each term's part, a dict by letter. In (u/s)^2."""
    def to_pandas(self) -> Any:
        """The points as a pandas DataFrame: tau_s, m, avar, adev, ci_low, ci_high, edf,
        rel_error, alpha, terms (needs pandas)."""
    def plot(
        self, ax: Any = None, fit: Optional[Dict[str, Any]] = None, deviation: bool = False, terms: bool = True
    ) -> Any:
        """Draws the curve on log-log matplotlib axes (a new figure when ``ax`` is None):
        the points with their intervals, with ``fit`` the model and (terms=True) each
        term dashed; deviation=True draws sigma, else sigma^2. Returns the axes."""
    def _repr_html_(self) -> str:
        """The settings and the points as HTML (what Jupyter shows)."""

def model(
    fit: Dict[str, Any], tau: npt.ArrayLike, terms: bool = False
) -> Union[npt.NDArray[np.float64], Dict[str, npt.NDArray[np.float64]]]:
    """The noise polynomial at ``tau`` (s) as the overlapping Allan variance sees it:
    sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2, in
    (u/s)^2. ``fit``: the dict ``fit()`` returns, or a dict of coefficients by letter (Q in
    u, N in u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2; None or absent: off).
    terms=True gives each term's part, a dict by letter. Raises ValueError."""

def allan_variance(
    x: npt.ArrayLike,
    dt: float,
    input: Optional[str] = None,
    estimator: str = "oavar",
    taus: Union[str, int, Sequence[int], npt.NDArray[np.integer], None] = None,
    confidence: Optional[float] = 0.6826894921370859,
    scale: float = 1.0,
    unit: Optional[str] = None,
) -> AllanCurve:
    """The variance curve of samples ``x`` taken every ``dt`` seconds.

    x: the samples (real numbers); a contiguous float64 array is taken without a NumPy
        copy (other arrays and lists are converted first; complex, object and text arrays
        are refused). The engine makes its one working copy, the cumulative sum.
    input: 'increments' (u per sample: the default, as for the CLI and unit files; an
        AnalysisWarning says so when it is not given), 'rate' (u/s) or 'angle'
        (cumulative u).
    estimator: oavar, avar, mvar, ohvar, hvar, totvar, mtotvar, htotvar, theo1, theobr,
        theoh.
    taus: None or 'octave' (m = 1, 2, 4, ...), 'decade', 'all', a number of points per
        decade, or a list (or 1-D array) of averaging factors m: [64] is m = 64 alone.
    confidence: level of the chi-squared intervals (None: none).
    scale: physical units per sample unit (the results are scaled; codes stay exact).
    unit: the rate unit after scale (deg/s, deg/h, rad/s, m/s^2, g, ...): ``fit`` then
        adds the coefficients in report units.

    Raises ValueError for an argument not understood or samples that cannot be analysed
    (too few, not finite: the message gives the index).
    """

def fit(
    curve: AllanCurve,
    method: str = "mpo",
    terms: str = "QNBKR",
    max_error: float = 0.1,
    tau_min: Optional[float] = None,
    tau_max: Optional[float] = None,
    skip_band_limited: bool = True,
) -> Dict[str, Any]:
    """The noise polynomial sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2
    + K^2 tau/3 + R^2 tau^2/2 fitted to the points with rel_error <= max_error (and tau in
    [tau_min, tau_max] s).

    method: 'mpo' (log-domain multi-parameter optimisation), 'ls' (IEEE 952 least
        squares), 'wls' (relative least squares).
    skip_band_limited: leave out the short-tau points a sensor's filter pulls below the
        fit (the default, as the CLI and the window do; False fits them too).
    Returns the fields of ``fit`` in ``analyze --format json``: method, terms, objective,
    coefficients (Q in u, N in u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2; None where
    off or not estimable), coefficient_units, report (values in report units, when the
    curve has a unit), residuals, misfit, misses_points, not_estimable; with fit_used
    (the points used), readouts (N at 1 s, K at 3 s, the deviation's minimum and B from
    it) and tangents (each term's IEEE 952 read-off, an upper bound).
    """

def analyze(path: Paths, **options: Any) -> List[Dict[str, Any]]:
    """Every channel of the files at ``path``, analysed and fitted as
    ``allan-studio analyze --format json`` does with the same options: its list
    ``channels``, bit for bit.

    Options are the CLI's, as keywords: dt=0.004 for --dt 0.004, tau_min=1.0 for
    --tau-min 1, True for a flag (ignore_gaps=True), a list for a comma list
    (columns=["gx", "gy"]); e.g. input, columns, scale, unit, method, terms, taus,
    max_error, estimator, confidence, binary, topic, and the preprocessing steps
    (trim_start="10min", outliers="mad:6", detrend, average, gaps, temp_comp).

    ``input`` keeps the CLI's default, 'increments' (an AnalysisWarning says so when it
    was not given for a text or binary file). Raises ValueError for options not
    understood (any keyword the CLI lacks, whatever its value), DataError for a file that
    cannot be read or analysed.
    """

def spectrum(path: Paths, **options: Any) -> List[Dict[str, Any]]:
    """The one-sided Welch PSD of each channel's rate ((u/s)^2/Hz over freq in Hz) with
    its white level N = sqrt(S/2) where the PSD is flat: ``allan-studio spectrum
    --format json`` with the same options (those of ``analyze``)."""

class Recording:
    """The samples of one file, before any scale factor or preprocessing."""

    file: str
    dt: float
    """Sample interval (s): given, else from the time column or the bag's stamps."""
    names: List[str]
    channels: Dict[str, npt.NDArray[np.float64]]
    units: Dict[str, str]
    """Channel units of ROS bags (gyro_* rad/s, accel_* m/s^2); empty otherwise."""
    temperature: Optional[npt.NDArray[np.float64]]
    time_column: Optional[str]
    topic: Optional[str]
    gaps: List[Tuple[int, int]]
    """Gaps read on over: (row before which samples are missing, how many)."""
    notes: List[str]
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

def read(path: PathArg, **options: Any) -> Recording:
    """The samples of the file at ``path`` as the analysis starts from them: text, raw
    binary (binary="i32le:8:0") or a ROS bag (.bag, .db3, .mcap or a ROS 2 bag folder;
    topic=...).

    Options: columns, dt, time_column, temperature_column, delimiter, decimal_comma,
    no_header, ignore_gaps, max_line_bytes, binary, topic (the CLI's meanings).
    """

def plan(
    dt: float,
    *,
    q: float = 0.0,
    n: float = 0.0,
    b: float = 0.0,
    k: float = 0.0,
    r: float = 0.0,
    targets: Union[Mapping[str, float], str, None] = None,
    samples: Optional[int] = None,
    estimator: str = "oavar",
    method: str = "mpo",
    max_error: float = 0.1,
) -> Dict[str, Any]:
    """How long to record at interval dt (s) for the expected noise levels so that each
    target term's relative standard uncertainty, predicted from the EDF of the points the
    fit uses, is within its target ({'B': 0.1} or 'B=10%,K=20%').

    q, n, b, k, r are in the coefficient units of the rate unit u/s (Q in u, N in
    u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2; fit()['coefficients']), not report
    units: N = 0.15 deg/sqrt(h) is n = 0.0025 deg/sqrt(s), B = 3 deg/h is b = 3/3600.

    Returns dt; with targets samples_needed, seconds_needed and uncertainty (per term at
    that length); with samples, uncertainty_at_samples.
    """

def report(
    unit_file: Union[str, bytes, "os.PathLike[str]"],
    format: str = "md",
    *,
    layout: str = "paper",
    terms: str = "QNBKR",
    max_error: float = 0.1,
    taus: str = "octave",
    bootstrap: int = 40,
    include_band_limited: bool = False,
    decimal_comma: bool = False,
) -> str:
    """The report of a unit file (TOML) as `allan-studio report` writes it: each
    characteristic per channel averaged over the runs, MPO beside LS, against the datasheet
    limits, with what produced it (files and their SHA-256, settings, steps).

    format: 'md', 'csv', 'json' or 'html'; layout: 'paper' or 'long'. Raises ValueError for
    options, DataError for files.
    """

def figure(
    unit_file: Union[str, bytes, "os.PathLike[str]"],
    format: str = "svg",
    *,
    channels: Optional[Sequence[str]] = None,
    width_mm: Optional[float] = None,
    height_mm: Optional[float] = None,
    dpi: Optional[float] = None,
    residuals: bool = True,
    terms: str = "QNBKR",
    max_error: float = 0.1,
    taus: str = "octave",
    bootstrap: int = 40,
) -> Union[str, bytes]:
    """The curves figure of a unit file as `allan-studio report --format svg|png` draws it:
    one log-log panel per channel (every run, intervals, the MPO fit and its terms,
    residuals below) and a caption naming the files. 'svg' gives a str, 'png' bytes.
    Raises ValueError for options, DataError for files.
    """
