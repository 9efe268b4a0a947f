"""What a sweep is: a base scenario, the fields it varies, a grid, a seed.

Distributions (``--vary PATH=DIST``)::

    normal(MEAN, STD)      uniform(LOW, HIGH)      choice(A, B, ...)

Grid (``--grid PATH=A:B:N`` — ``N`` values from ``A`` to ``B`` inclusive — or
``--grid PATH=V1,V2,...``); several grids form their Cartesian product, and
every grid point runs ``samples`` replicates.

Seeding: sample ``index = grid_point * samples + replicate``. Its random
stream is ``np.random.SeedSequence([sweep_seed, replicate])``, split into one
child for the ``--vary`` draws and one for the mission's own seed (current
forecast error, navigation drift). Replicate ``r`` therefore sees the same
draws at every grid point (common random numbers: differences between grid
points are not blurred by sampling noise), and any sample can be rebuilt from
``(spec, index)`` alone — re-running it gives the same result.
"""

from __future__ import annotations

import json
import math
import operator
import re
from dataclasses import dataclass

import numpy as np

from seadeploy.scenario.errors import ScenarioError
from seadeploy.sweep.paths import check_path, check_value_kind, full_mapping, set_path

__all__ = ["DistNormal", "DistUniform", "DistChoice", "parse_distribution", "Vary", "Grid", "parse_vary",
           "parse_grid", "Requirement", "parse_requirement", "Quantity", "QUANTITIES", "parse_quantity",
           "SampleDef", "SweepSpec", "build_spec"]


# --- distributions ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class DistNormal:
    mean: float
    std: float

    def draw(self, rng: np.random.Generator):
        return float(rng.normal(self.mean, self.std))

    def representatives(self) -> tuple:
        return (self.mean,)

    def __str__(self) -> str:
        return f"normal({self.mean:g}, {self.std:g})"


@dataclass(frozen=True)
class DistUniform:
    low: float
    high: float

    def draw(self, rng: np.random.Generator):
        return float(rng.uniform(self.low, self.high))

    def representatives(self) -> tuple:
        return (self.low, self.high)

    def __str__(self) -> str:
        return f"uniform({self.low:g}, {self.high:g})"


@dataclass(frozen=True)
class DistChoice:
    values: tuple

    def draw(self, rng: np.random.Generator):
        return self.values[int(rng.integers(len(self.values)))]

    def representatives(self) -> tuple:
        return self.values

    def __str__(self) -> str:
        return f"choice({', '.join(map(str, self.values))})"


_CALL = re.compile(r"^\s*([a-z_]+)\s*\((.*)\)\s*$", re.S)


def _literal(token: str):
    """A number, true/false/null or a (quoted or bare) string."""
    token = token.strip()
    try:
        return json.loads(token)
    except ValueError:
        return token.strip("'\"")


def _number(token: str, what: str) -> float:
    v = _literal(token)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ScenarioError(f"{what}: '{token.strip()}' is not a finite number")
    return float(v)


def parse_distribution(text: str, *, what: str = "distribution"):
    """``normal(m, s)`` | ``uniform(a, b)`` | ``choice(x, y, ...)``."""
    m = _CALL.match(text)
    allowed = "normal(MEAN, STD), uniform(LOW, HIGH), choice(A, B, ...)"
    if m is None:
        raise ScenarioError(f"{what}: cannot read '{text}'; allowed: {allowed}")
    name, args = m.group(1), [a for a in m.group(2).split(",")]
    if name == "choice":
        values = tuple(_literal(a) for a in args if a.strip())
        if not values:
            raise ScenarioError(f"{what}: choice() needs at least one value")
        return DistChoice(values)
    if name not in ("normal", "uniform"):
        raise ScenarioError(f"{what}: unknown distribution '{name}'; allowed: {allowed}")
    if len(args) != 2:
        raise ScenarioError(f"{what}: {name}() takes 2 numbers, got {len(args)}")
    a, b = (_number(x, what) for x in args)
    if name == "normal":
        if b < 0:
            raise ScenarioError(f"{what}: normal() needs STD >= 0, got {b:g}")
        return DistNormal(a, b)
    if b < a:
        raise ScenarioError(f"{what}: uniform() needs LOW <= HIGH, got {a:g} > {b:g}")
    return DistUniform(a, b)


# --- varied fields and grids -----------------------------------------------------------------------

@dataclass(frozen=True)
class Vary:
    path: str
    steps: tuple
    dist: object


@dataclass(frozen=True)
class Grid:
    path: str
    steps: tuple
    values: tuple


def _split_assignment(text: str, flag: str) -> tuple[str, str]:
    if "=" not in text:
        raise ScenarioError(f"{flag} '{text}': expected PATH=VALUE")
    path, rhs = text.split("=", 1)
    return path.strip(), rhs.strip()


def parse_vary(text: str, base: dict) -> Vary:
    """``PATH=DIST`` checked against the full scenario mapping ``base``."""
    path, rhs = _split_assignment(text, "--vary")
    steps = check_path(base, path)
    return Vary(path, steps, parse_distribution(rhs, what=f"--vary {path}"))


def parse_grid(text: str, base: dict) -> Grid:
    """``PATH=A:B:N`` (``N`` values, ends included) or ``PATH=V1,V2,...``."""
    path, rhs = _split_assignment(text, "--grid")
    steps = check_path(base, path)
    what = f"--grid {path}"
    if ":" in rhs:
        parts = rhs.split(":")
        if len(parts) != 3:
            raise ScenarioError(f"{what}: expected START:STOP:N, got '{rhs}'")
        a, b = _number(parts[0], what), _number(parts[1], what)
        try:
            n = int(parts[2])
        except ValueError:
            raise ScenarioError(f"{what}: N must be a whole number, got '{parts[2]}'") from None
        if n < 1:
            raise ScenarioError(f"{what}: N must be at least 1, got {n}")
        values = tuple(float(v) for v in np.linspace(a, b, n)) if n > 1 else (a,)
    else:
        values = tuple(_literal(v) for v in rhs.split(",") if v.strip())
        if not values:
            raise ScenarioError(f"{what}: no values")
    return Grid(path, steps, values)


# --- requirements and quantities -------------------------------------------------------------------

_OPS = {"<=": operator.le, "<": operator.lt, ">=": operator.ge, ">": operator.gt}


@dataclass(frozen=True)
class Requirement:
    quantity: str
    op: str
    value: float

    def met(self, x: np.ndarray) -> np.ndarray:
        """Element-wise; a missing value (NaN) does not meet the requirement."""
        x = np.asarray(x, dtype=float)
        with np.errstate(invalid="ignore"):
            return np.where(np.isnan(x), False, _OPS[self.op](x, self.value))

    def __str__(self) -> str:
        return f"{self.quantity} {self.op} {self.value:g}"


@dataclass(frozen=True)
class Quantity:
    """One output column: a dotted path into the results dict, or ``deployed/capsules``."""

    name: str
    source: str
    description: str = ""

    def extract(self, results: dict) -> float:
        if self.source == "deployed_fraction":
            s = results.get("summary", {})
            n = s.get("capsules") or 0
            return float(s.get("deployed", 0)) / n if n else math.nan
        node = results
        for key in self.source.split("."):
            if isinstance(node, list):
                try:
                    node = node[int(key)]
                except (ValueError, IndexError):
                    return math.nan
            elif isinstance(node, dict) and key in node:
                node = node[key]
            else:
                return math.nan
        if isinstance(node, bool):
            return float(node)
        return float(node) if isinstance(node, (int, float)) else math.nan


QUANTITIES: dict[str, Quantity] = {q.name: q for q in (
    Quantity("placement_error_mean_m", "summary.placement_error_mean_m", "mean landing error over capsules (m)"),
    Quantity("placement_error_max_m", "summary.placement_error_max_m", "worst landing error (m)"),
    Quantity("deployed_fraction", "deployed_fraction", "capsules deployed / capsules (-)"),
    Quantity("failed_capsules", "summary.failed", "capsules that failed (-)"),
    Quantity("energy_used_J", "platform.energy_used_J", "carrier energy used (J)"),
    Quantity("mission_end_s", "summary.mission_end_s", "time of the last event (s)"),
    Quantity("doa_rmse_deg", "arrays.0.doa_rmse_deg.deployed", "UICSA: DOA RMSE of the deployed array (deg)"),
    Quantity("network_connected", "network.connected", "UDSN: network connected (1) or not (0)"),
    Quantity("network_coverage_area_m2", "network.coverage_area_m2", "UDSN: area covered by the nodes (m^2)"),
)}


def parse_quantity(text: str) -> Quantity:
    """``NAME=RESULTS.PATH`` (an extra output column read from results.json)."""
    name, src = _split_assignment(text, "--quantity")
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
        raise ScenarioError(f"--quantity '{text}': NAME must be an identifier")
    if name in QUANTITIES or name in _RESERVED:
        raise ScenarioError(f"--quantity '{text}': '{name}' is already a column")
    return Quantity(name, src, f"results.{src}")


def parse_requirement(text: str, quantities) -> Requirement:
    """``QTY<=VALUE`` (also ``<``, ``>=``, ``>``) over a known quantity."""
    m = re.fullmatch(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*(<=|>=|<|>)\s*(\S+)\s*", text)
    if m is None:
        raise ScenarioError(f"--require '{text}': expected QUANTITY<=VALUE (or <, >=, >)")
    name, op, value = m.groups()
    if name not in quantities:
        import difflib

        close = difflib.get_close_matches(name, list(quantities), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise ScenarioError(f"--require '{text}': unknown quantity '{name}'{hint}; known: "
                            f"{', '.join(quantities)}")
    return Requirement(name, op, _number(value, f"--require {name}"))


_RESERVED = ("index", "grid_point", "replicate", "seed", "status", "error", "wall_s")


# --- the sweep -------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SampleDef:
    """One sample: its index, where it sits in the design, its values and its mission seed."""

    index: int
    grid_point: int
    replicate: int
    seed: int
    values: dict  # column name (the path text) -> value


@dataclass(frozen=True)
class SweepSpec:
    """A whole sweep; picklable, so workers rebuild any sample from ``(spec, index)``."""

    scenario_file: str
    base: dict
    samples: int
    seed: int
    varies: tuple[Vary, ...] = ()
    grids: tuple[Grid, ...] = ()
    quantities: tuple[Quantity, ...] = tuple(QUANTITIES.values())
    requirements: tuple[Requirement, ...] = ()

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return tuple(len(g.values) for g in self.grids)

    @property
    def n_grid_points(self) -> int:
        return int(np.prod(self.grid_shape)) if self.grids else 1

    @property
    def total(self) -> int:
        return self.samples * self.n_grid_points

    @property
    def parameter_columns(self) -> tuple[str, ...]:
        return tuple(g.path for g in self.grids) + tuple(v.path for v in self.varies)

    def sample(self, index: int) -> SampleDef:
        if not 0 <= index < self.total:
            raise ScenarioError(f"sample index {index} is out of range: the sweep has {self.total} samples",
                                field="--sample")
        gp, rep = divmod(index, self.samples)
        values = {}
        if self.grids:
            for g, k in zip(self.grids, np.unravel_index(gp, self.grid_shape)):
                values[g.path] = g.values[int(k)]
        vary_ss, run_ss = np.random.SeedSequence([self.seed, rep]).spawn(2)
        rng = np.random.default_rng(vary_ss)
        for v in self.varies:
            values[v.path] = v.dist.draw(rng)
        seed = int(run_ss.generate_state(1, np.uint64)[0] >> np.uint64(1))  # fits int64 columns
        return SampleDef(index, int(gp), int(rep), seed, values)

    def mapping_for(self, sample: SampleDef) -> dict:
        data = self.base
        for col, steps in self._steps().items():
            data = set_path(data, steps, sample.values[col])
        return data

    def scene_for(self, sample: SampleDef):
        from seadeploy.scenario.load import parse_scenario

        return parse_scenario(self.mapping_for(sample), file=self.scenario_file)

    def _steps(self) -> dict:
        return {g.path: g.steps for g in self.grids} | {v.path: v.steps for v in self.varies}

    def fingerprint(self) -> dict:
        """What must match for ``--resume`` to continue a sweep on disk."""
        return {
            "base": self.base, "samples": self.samples, "seed": self.seed,
            "vary": [f"{v.path}={v.dist}" for v in self.varies],
            "grid": [[g.path, list(g.values)] for g in self.grids],
            "quantities": [[q.name, q.source] for q in self.quantities],
        }


def build_spec(scene, *, scenario_file: str, samples: int, seed: int | None = None, vary=(), grid=(),
               quantities=(), require=()) -> SweepSpec:
    """Parse and check every option; raises :class:`ScenarioError` before anything runs."""
    if samples < 1:
        raise ScenarioError(f"--samples must be at least 1, got {samples}", field="--samples")
    base = full_mapping(scene)
    varies = tuple(parse_vary(t, base) for t in vary)
    grids = tuple(parse_grid(t, base) for t in grid)
    paths = [x.path for x in (*grids, *varies)]
    dup = sorted({p for p in paths if paths.count(p) > 1})
    if dup:
        raise ScenarioError(f"the path '{dup[0]}' is swept twice", field=dup[0])
    qs = dict(QUANTITIES)
    for t in quantities:
        q = parse_quantity(t)
        qs[q.name] = q
    reqs = tuple(parse_requirement(t, qs) for t in require)
    if seed is None:
        seed = int(scene.seed)
    if seed < 0:
        raise ScenarioError(f"--seed must be >= 0, got {seed}", field="--seed")
    spec = SweepSpec(scenario_file, base, int(samples), int(seed), varies, grids, tuple(qs.values()), reqs)
    _preflight(spec)
    return spec


def _preflight(spec: SweepSpec) -> None:
    """Each swept value alone (normal: its mean, uniform: both ends, choice/grid: each value) must
    give a valid scenario; a draw that falls outside a field's range later fails only its sample."""
    from seadeploy.scenario.load import parse_scenario

    def check(path, steps, value, flag):
        check_value_kind(spec.base, steps, value, flag)
        try:
            parse_scenario(set_path(spec.base, steps, value), file=spec.scenario_file)
        except ScenarioError as e:
            raise ScenarioError(f"{flag} {path}={value!r} gives an invalid scenario: {e.field or ''}"
                                f"{': ' if e.field else ''}{e.message}", file=spec.scenario_file,
                                field=path) from None

    for g in spec.grids:
        for value in g.values:
            check(g.path, g.steps, value, "--grid")
    for v in spec.varies:
        for value in v.dist.representatives():
            check(v.path, v.steps, value, "--vary")
