"""Typed answers: one dataclass per endpoint, built from the answer's JSON.

Lists of numbers are numpy arrays when the client's ``arrays`` is "numpy"
(float, or int for index lists such as ``ambiguous``), plain lists
otherwise; lists of strings stay lists, lists of booleans are bool arrays.

**null.**  JSON has no infinity: a member that may be unbounded is written
null (docs/api.md, "No NaN, no infinity").  Those members, and only those,
read a null as infinity, the same in scalars and in arrays, with numpy or
without: ``mu_limit``, ``friction_margin``, ``y1_uncontrolled``,
``y1_uncontrolled_peak`` and ``amplification`` become ``math.inf``, and
``target_margin`` (1 - peak/ya, the peak unbounded) ``-math.inf``.  Every
other null keeps its own meaning and is ``None``: ``meets_target`` not
certified, ``viscous_baseline`` none exists, ``best_peak`` none yet.  A
member the answer does not have is ``None`` too.

Each result keeps ``raw``, the answer's JSON exactly as parsed (nulls as
None, lists as lists), ``data``, the same converted as above, and
``extra``, the members its class does not name (one the service learns
later, say).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

try:  # numpy is optional: without it, lists stay lists.
    import numpy
except ImportError:  # pragma: no cover - depends on the machine
    numpy = None

# The members whose null means unbounded, and the infinity it stands for.
UNBOUNDED = {"mu_limit": math.inf, "friction_margin": math.inf,
             "y1_uncontrolled": math.inf, "y1_uncontrolled_peak": math.inf,
             "amplification": math.inf, "target_margin": -math.inf}


def convert(value: Any, arrays: str, name: str | None = None) -> Any:
    """value (parsed JSON) with the unbounded nulls of member name as
    infinities and, with arrays "numpy", its lists of numbers as arrays."""
    if isinstance(value, dict):
        return {k: convert(v, arrays, k) for k, v in value.items()}
    infinity = UNBOUNDED.get(name)
    if value is None:
        return infinity
    if not isinstance(value, list):
        return value
    if infinity is not None:
        value = [infinity if v is None else v for v in value]
    if arrays == "numpy" and value:
        if all(isinstance(v, bool) for v in value):
            return numpy.array(value, dtype=bool)
        if all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            return numpy.array(value, dtype=numpy.int64)
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            return numpy.array(value, dtype=float)
    return [convert(v, arrays, name) if isinstance(v, (dict, list)) else v
            for v in value]


@dataclass
class _Typed:
    """Fields from the converted answer's members of the same names; the
    rest in extra.  _nested: members that are typed objects (a class) or
    lists of them (a one-class list)."""
    extra: dict = field(default_factory=dict, repr=False)
    _nested: ClassVar[dict] = {}

    @classmethod
    def from_data(cls, data: dict):
        names = {f.name for f in fields(cls)} - {"extra", "raw", "data"}
        kwargs = {name: _nest(cls._nested.get(name), data[name])
                  for name in names if name in data}
        return cls(**kwargs, extra={k: v for k, v in data.items() if k not in names})


def _nest(kind, value):
    if kind is None or value is None:
        return value
    if isinstance(kind, list):
        return [kind[0].from_data(v) for v in value]
    return kind.from_data(value)


@dataclass
class Peak(_Typed):
    """A maximum of y1 (of the design's quantity): at omega (SI requests:
    frequency_hz, and x1 in m, velocity_m_s or acceleration_m_s2)."""
    omega: float | None = None
    y1: float | None = None
    frequency_hz: float | None = None
    x1: float | None = None
    velocity_m_s: float | None = None
    acceleration_m_s2: float | None = None


@dataclass
class ExactPeak(Peak):
    """The certified exact peak (docs/api.md "design"), its humps largest
    first."""
    converged: bool | None = None
    humps: list | None = None
    _nested: ClassVar[dict] = {"humps": [Peak]}


@dataclass
class Result(_Typed):
    """What every typed answer has besides its members."""
    raw: dict | None = field(default=None, repr=False)
    data: dict | None = field(default=None, repr=False)

    @classmethod
    def from_answer(cls, raw: dict, arrays: str):
        data = convert(raw, arrays)
        result = cls.from_data(data)
        result.raw, result.data = raw, data
        return result


@dataclass
class Response(Result):
    """POST /response: the steady amplitudes at each frequency."""
    method: str | None = None
    system: dict | None = None
    physical: dict | None = None
    omega: Any = None
    y1: Any = None
    y2: Any = None
    stroke: Any = None
    friction_force: Any = None
    regime: list | None = None
    mu_limit: Any = None
    y1_uncontrolled: Any = None
    peak: Peak | None = None
    converged: Any = None
    ambiguous: Any = None
    frequency_hz: Any = None
    x1: Any = None
    x2: Any = None
    stroke_m: Any = None
    friction_force_n: Any = None
    load: dict | None = None          # with a load member: its echo,
    acceleration: Any = None          # and the primary's absolute acceleration
    acceleration_m_s2: Any = None
    _nested: ClassVar[dict] = {"peak": Peak}


@dataclass
class LimitFriction(Result):
    """POST /limit-friction: mu_limit at each frequency, the resonances."""
    system: dict | None = None
    physical: dict | None = None
    omega: Any = None
    frequency_hz: Any = None
    mu_limit: Any = None
    friction_margin: Any = None
    regime: list | None = None
    resonances: dict | None = None


@dataclass
class _DesignFields(_Typed):
    """What a design, an inverse design and their alternatives share."""
    omega_a: float | None = None
    mu: float | None = None
    xi2: float | None = None
    peak: Peak | None = None
    peak_exact: ExactPeak | None = None
    robustness: dict | None = None
    k2: float | None = None
    c2: float | None = None
    peak_outside_band: Peak | None = None  # with a band
    stroke_peak: float | None = None       # with max_stroke
    stroke_peak_m: float | None = None
    meets_stroke: bool | None = None
    _nested: ClassVar[dict] = {"peak": Peak, "peak_exact": ExactPeak,
                               "peak_outside_band": Peak}


@dataclass
class Alternative(_DesignFields):
    """Another root of a design (r, meets_target... for an inverse one)."""
    r: float | None = None
    meets_target: bool | None = None
    target_margin: float | None = None


@dataclass
class Design(Result, _DesignFields):
    """POST /design: the optimum absorber for a mass ratio."""
    criterion: str | None = None
    r: float | None = None
    fe: float | None = None
    xi1: float | None = None
    physical: dict | None = None
    viscous_baseline: dict | None = None
    y1_uncontrolled_peak: float | None = None
    unique: bool | None = None
    alternatives: list | None = None
    evaluations: int | None = None
    load: dict | None = None
    omega_band: dict | None = None
    frequency_band: dict | None = None
    quantity: str | None = None
    max_stroke: float | None = None
    _nested: ClassVar[dict] = {**_DesignFields._nested, "alternatives": [Alternative]}


@dataclass
class InverseDesign(Design):
    """POST /inverse-design: the smallest absorber keeping y1 at ya."""
    ya: float | None = None
    margin: float | None = None
    m2: float | None = None
    meets_target: bool | None = None
    meets_target_reason: str | None = None
    target_margin: float | None = None


@dataclass
class Simulation(Result):
    """POST /simulate: the exact motion at one frequency, from rest."""
    system: dict | None = None
    physical: dict | None = None
    omega: float | None = None
    frequency_hz: float | None = None
    periods: int | None = None
    record_periods: int | None = None
    samples_per_period: int | None = None
    t: Any = None
    y1: Any = None
    y2: Any = None
    friction_force: Any = None
    regime: list | None = None
    steady: dict | None = None
    events: dict | None = None
    time_s: Any = None
    x1: Any = None
    x2: Any = None
    friction_force_n: Any = None


@dataclass
class Robustness(Result):
    """POST /robustness: the peak against the force level and the tuning."""
    method: str | None = None
    system: dict | None = None
    physical: dict | None = None
    force: dict | None = None
    detuning: dict | None = None


TYPES = {"response": Response, "limit-friction": LimitFriction, "design": Design,
         "inverse-design": InverseDesign, "simulate": Simulation,
         "robustness": Robustness}


def typed(endpoint: str, raw: dict, arrays: str = "list") -> Result:
    """The typed result of an answer (parsed JSON) of endpoint."""
    return TYPES[endpoint].from_answer(raw, arrays)
