"""Type stubs of orphanfree's native module (the Rust extension). Everything here is
re-exported by ``orphanfree``; see the docstrings there and on each object."""

from os import PathLike
from typing import Any, Literal, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base

__version__: str
__all__ = [
    "__version__",
    "Metric",
    "Uniform",
    "PerSite",
    "PiecewiseConstant",
    "PiecewiseLinear",
    "read_medit",
    "write_medit",
    "Diagram",
    "read_input",
    "read_sites",
    "Witnesses",
    "Orphans",
    "Certificate",
    "WalkResult",
    "certify",
    "walk",
    "Net",
    "Theorem",
    "net",
    "theorem",
    "Dual",
    "MeshResult",
    "dual",
    "mesh",
    "render",
]

_ArrayLike = npt.ArrayLike
_PathType = Union[str, PathLike]
_Box = Tuple[Tuple[float, float], Tuple[float, float]]
_DistanceName = Literal["ls", "dw"]
_Verdict = Literal["certified", "orphans", "not_star_shaped", "undecided"]
_Floats1 = npt.NDArray[np.float64]
_Floats2 = npt.NDArray[np.float64]
_Ints1 = npt.NDArray[np.int64]
_Ints2 = npt.NDArray[np.int64]
_Int32s = npt.NDArray[np.int32]

@disjoint_base
class Metric:
    """A metric field: a symmetric positive definite tensor ``[a, b, c]`` at every
    point. Build one of its kinds; immutable."""

    @property
    def kind(self) -> Literal["uniform", "per_site", "piecewise_constant", "piecewise_linear"]: ...
    @property
    def tensors(self) -> _Floats2:
        """``(K, 3)``: one, one per site, per triangle or per vertex."""
    @property
    def vertices(self) -> Optional[_Floats2]:
        """``(V, 2)``, or ``None`` without a mesh."""
    @property
    def triangles(self) -> Optional[_Ints2]:
        """``(T, 3)`` counter-clockwise, or ``None`` without a mesh."""
    def tensors_at(self, points: _ArrayLike) -> _Floats2:
        """The metric at ``(M, 2)`` points, ``(M, 3)``, rounded once per entry."""

@final
class Uniform(Metric):
    def __new__(cls, tensor: _ArrayLike) -> Uniform: ...

@final
class PerSite(Metric):
    def __new__(cls, tensors: _ArrayLike) -> PerSite: ...

@final
class PiecewiseConstant(Metric):
    def __new__(cls, vertices: _ArrayLike, triangles: _ArrayLike, tensors: _ArrayLike) -> PiecewiseConstant: ...

@final
class PiecewiseLinear(Metric):
    def __new__(cls, vertices: _ArrayLike, triangles: _ArrayLike, tensors: _ArrayLike) -> PiecewiseLinear: ...

def read_medit(mesh: _PathType, sol: _PathType) -> Union[PiecewiseLinear, PiecewiseConstant]: ...
def write_medit(
    mesh: _PathType,
    metric: Metric,
    sol: Optional[_PathType] = None,
    *,
    points: Optional[_ArrayLike] = None,
    triangles: Optional[_ArrayLike] = None,
) -> None: ...

@final
class Diagram:
    def __new__(
        cls,
        sites: _ArrayLike,
        metric: Metric,
        distance: _DistanceName = "ls",
        domain: Optional[_ArrayLike] = None,
    ) -> Diagram: ...
    @property
    def sites(self) -> _Floats2:
        """``(N, 2)``, read-only."""
    @property
    def metric(self) -> Metric: ...
    @property
    def distance(self) -> _DistanceName: ...
    @property
    def domain(self) -> _Box: ...
    def __len__(self) -> int: ...
    def nearest(self, points: _ArrayLike) -> _Ints1:
        """``(M,)``: the lowest-index nearest site of each point."""
    def nearest_sites(self, points: _ArrayLike) -> list[_Ints1]:
        """Every nearest site (ties) of each point."""
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str) -> Diagram: ...
    @staticmethod
    def read(path: _PathType) -> Diagram: ...

def read_input(path: _PathType) -> dict[str, Any]:
    """``distance``, ``domain``, ``sites`` (or ``None``), ``metric``, ``net`` (or ``None``)."""

def read_sites(path: _PathType) -> _Floats2: ...

@final
class Witnesses:
    @property
    def sample(self) -> Optional[_Ints1]:
        """A walk's violating sample indices; ``None`` for a certificate."""
    @property
    def site(self) -> _Ints1: ...
    @property
    def point(self) -> _Floats2: ...
    @property
    def t(self) -> _Floats1: ...
    @property
    def competitor(self) -> _Ints1: ...
    @property
    def t_exact(self) -> list[Optional[str]]: ...
    @property
    def per_triangle(self) -> list[list[Tuple[int, int]]]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, k: int, /) -> dict[str, Any]: ...

@final
class Orphans:
    @property
    def site(self) -> _Ints1: ...
    @property
    def point(self) -> _Floats2: ...
    @property
    def area(self) -> _Floats1: ...
    def __len__(self) -> int: ...
    def __getitem__(self, k: int, /) -> dict[str, Any]: ...

@final
class Certificate:
    @property
    def verdict(self) -> _Verdict: ...
    @property
    def witnesses(self) -> Witnesses: ...
    @property
    def orphans(self) -> Orphans: ...
    @property
    def undecided(self) -> npt.NDArray[np.float64]:
        """``(U, 2, 2)`` boxes ``[[x0, y0], [x1, y1]]``."""
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def eps_upper(self) -> float: ...
    def __bool__(self) -> bool: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str) -> Certificate: ...
    @staticmethod
    def read(path: _PathType) -> Certificate: ...
    def check(self, diagram: Diagram) -> None:
        """Raises ``ValueError`` naming the first item that does not hold."""

@final
class WalkResult:
    @property
    def verdict(self) -> Literal["no_violation", "violated"]: ...
    @property
    def samples(self) -> int: ...
    @property
    def segments(self) -> int: ...
    @property
    def violations(self) -> Witnesses: ...
    @property
    def stages(self) -> dict[str, int]: ...
    def __bool__(self) -> bool: ...
    def to_json(self) -> str: ...

def certify(
    diagram: Diagram,
    *,
    max_depth: int = 10,
    cover_depth: int = 6,
    max_cells: Optional[int] = None,
    time_limit: Optional[float] = None,
    orphan_search: bool = True,
    orphan_cells: Optional[int] = None,
) -> Certificate: ...
def walk(diagram: Diagram, samples: Optional[_ArrayLike] = None, *, grid: int = 64, seed: int = 1) -> WalkResult: ...

@final
class Net:
    @property
    def sites(self) -> _Floats2: ...
    @property
    def count(self) -> int: ...
    @property
    def eps(self) -> float: ...
    @property
    def eps_bound(self) -> Optional[float]: ...
    @property
    def certificate(self) -> Optional[Certificate]: ...
    @property
    def certify_runs(self) -> int: ...
    @property
    def packing_holds(self) -> bool: ...
    @property
    def packing_violation(self) -> Optional[Tuple[int, int]]: ...
    @property
    def boundary_sites(self) -> int: ...
    @property
    def side_ratio(self) -> Optional[float]: ...
    @property
    def candidates(self) -> int: ...
    @property
    def history(self) -> _Floats1: ...
    @property
    def distance(self) -> _DistanceName: ...
    @property
    def domain(self) -> _Box: ...
    @property
    def metric(self) -> Metric: ...
    def diagram(self) -> Diagram: ...
    def to_json(self) -> str: ...
    def write_medit(self, mesh: _PathType, sol: Optional[_PathType] = None) -> None: ...
    def __len__(self) -> int: ...

def net(
    metric: Metric,
    count: Optional[int] = None,
    eps: Optional[float] = None,
    *,
    distance: _DistanceName = "ls",
    domain: Optional[_ArrayLike] = None,
    seeds: Optional[_ArrayLike] = None,
    boundary: Union[bool, float, None] = None,
    until_certified: bool = False,
    bound: bool = False,
    candidates: Optional[int] = None,
    seed: int = 1,
    max_count: int = 1_000_000,
    max_depth: int = 10,
) -> Net: ...

@final
class Theorem:
    @property
    def theorem(self) -> Literal[1, 2]: ...
    @property
    def eps(self) -> Optional[float]: ...
    @property
    def is_net(self) -> bool: ...
    @property
    def packing_violation(self) -> Optional[Tuple[int, int]]: ...
    @property
    def sigma_lower(self) -> Optional[float]: ...
    @property
    def sigma_upper(self) -> Optional[float]: ...
    @property
    def product(self) -> Optional[float]: ...
    @property
    def threshold(self) -> float: ...
    @property
    def applies(self) -> bool: ...
    def __bool__(self) -> bool: ...

def theorem(diagram: Diagram, *, eps: Optional[float] = None, max_depth: int = 10) -> Theorem: ...

@final
class Dual:
    @property
    def verdict(self) -> Literal["embedded", "not_embedded", "undecided"]: ...
    @property
    def triangles(self) -> _Int32s:
        """``(T, 3)`` int32, counter-clockwise."""
    @property
    def edges(self) -> _Int32s: ...
    @property
    def sites(self) -> _Floats2: ...
    @property
    def diagram(self) -> Diagram: ...
    @property
    def disk(self) -> bool: ...
    @property
    def covers_domain(self) -> bool: ...
    @property
    def boundary(self) -> list[_Int32s]: ...
    @property
    def evidence(self) -> list[dict[str, Any]]: ...
    @property
    def vertices(self) -> list[dict[str, Any]]: ...
    @property
    def degenerate(self) -> list[dict[str, Any]]: ...
    @property
    def edge_proofs(self) -> list[dict[str, Any]]: ...
    @property
    def undecided(self) -> list[dict[str, Any]]: ...
    @property
    def certificate(self) -> Certificate: ...
    @property
    def stats(self) -> dict[str, Any]: ...
    def __bool__(self) -> bool: ...
    def to_json(self) -> str: ...
    def to_meshio(self, dim: Literal[2, 3] = 2) -> Any:
        """A ``meshio.Mesh`` (points ``(N, dim)``)."""
    def write(self, path: _PathType) -> None: ...

def dual(
    diagram: Diagram,
    *,
    max_depth: int = 10,
    max_cells: Optional[int] = None,
    time_limit: Optional[float] = None,
    extra_depth: int = 24,
    cells_per_leaf: int = 1024,
) -> Dual: ...

@final
class MeshResult:
    @property
    def points(self) -> _Floats2: ...
    @property
    def triangles(self) -> _Int32s: ...
    @property
    def proven(self) -> bool: ...
    @property
    def verdict(self) -> Literal["proven", "not_proven"]: ...
    @property
    def dual(self) -> Dual: ...
    @property
    def quality(self) -> dict[str, float]: ...
    @property
    def quality_mmg(self) -> dict[str, float]: ...
    @property
    def quality_text(self) -> str: ...
    @property
    def rounds(self) -> list[dict[str, Any]]: ...
    @property
    def shaping_seconds(self) -> float: ...
    @property
    def seconds(self) -> float: ...
    def __bool__(self) -> bool: ...
    def to_json(self) -> str: ...
    def to_meshio(self, dim: Literal[2, 3] = 2) -> Any: ...
    def write(self, path: _PathType) -> None: ...

def mesh(
    metric: Metric,
    domain: Optional[_ArrayLike] = None,
    *,
    distance: _DistanceName = "ls",
    net_radius: Optional[float] = None,
    side_spacing: Optional[float] = None,
    shape_rounds: Optional[int] = None,
    smoothing_steps: Optional[int] = None,
    max_rounds: Optional[int] = None,
) -> MeshResult: ...
def render(
    diagram: Diagram,
    path: _PathType,
    certificate: Optional[Certificate] = None,
    *,
    certify: bool = False,
    dual: Union[bool, Dual, None] = None,
    size: int = 800,
    ellipses: bool = False,
    ellipse_scale: Optional[float] = None,
    labels: bool = False,
    legend: bool = True,
    vtk: Union[_PathType, Sequence[_PathType], None] = None,
) -> Tuple[int, int]: ...
