"""Motion graphs from motion-capture clips, scored by a perceptual metric (docs/python.md)."""

from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]

class InputError(ValueError):
    """A problem with an input file or value."""
    file: str
    line: int  # from 1; 0 when not known
    column: int
    message: str

class SettingsError(ValueError):
    """A setting out of its range."""
    field: str
    message: str

class Clip:
    """A motion clip: a skeleton and every point's local rotation and translation."""
    name: str
    @property
    def source(self) -> str: ...
    @property
    def frame_time(self) -> float: ...
    @property
    def frames(self) -> int: ...
    @property
    def fps(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def joints(self) -> list[str]:
        """Every point's name, joints and end sites (<parent>_EndSite), in file order."""
    @property
    def parents(self) -> list[int]:
        """Each point's parent index, -1 for the root; parents come first."""
    @property
    def offsets(self) -> npt.NDArray[np.float64]:
        """points x 3: rest offsets from the parents, file units."""
    rotations: npt.NDArray[np.float64]
    """frames x points x 4: local rotations as unit quaternions (x, y, z, w); a copy, set it whole."""
    translations: npt.NDArray[np.float64]
    """frames x points x 3: local translations from the parent, file units; a copy, set it whole."""

def load_bvh(path: _Path) -> Clip: ...
def load_bvh_files(paths: Sequence[_Path], threads: int = 0) -> list[Clip]: ...
def parse_bvh(text: str, name: str) -> Clip: ...
def save_bvh(clip: Clip, path: _Path) -> None: ...

class WorldMotion:
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """frames x points x 3, file units."""
    @property
    def rotations(self) -> npt.NDArray[np.float64]:
        """frames x points x 4, world rotations (x, y, z, w)."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """frames x points x 3, file units per second."""
    @property
    def frame_time(self) -> float: ...

def forward_kinematics(clip: Clip) -> WorldMotion: ...
def find_pelvis(clip: Clip) -> int: ...

class Metric:
    @staticmethod
    def load(path: _Path) -> Metric: ...
    @staticmethod
    def parse(text: str, source: str = "metric") -> Metric: ...
    @staticmethod
    def default() -> Metric: ...
    def to_json(self, indent: int = 2) -> str: ...

def score_matrix(a: Clip, b: Optional[Clip] = None, metric: Optional[Metric] = None,
                 threads: int = 0) -> npt.NDArray[np.float32]:
    """Every frame of a (rows) against every frame of b (default a), at the metric's rate. Releases the GIL."""

class Period:
    @property
    def start_frame(self) -> int: ...
    @property
    def period_frames(self) -> int: ...
    @property
    def period_seconds(self) -> float: ...
    @property
    def clarity(self) -> float: ...

def find_period(clip: Clip, metric: Optional[Metric] = None) -> Period: ...
def compare_clips(a: Clip, b: Clip, metric: Optional[Metric] = None, slope_limit: int = 2) -> dict[str, Any]:
    """{distance: float, curve: N x 2 int array, grid: float32 array, period_a, period_b}."""
def clip_distances(clips: Sequence[Clip], metric: Optional[Metric] = None,
                   threads: int = 0) -> npt.NDArray[np.float64]: ...

class TransitionCandidate:
    @property
    def from_clip(self) -> int: ...
    @property
    def from_frame(self) -> int: ...
    @property
    def to_clip(self) -> int: ...
    @property
    def to_frame(self) -> int: ...
    @property
    def score(self) -> float: ...

def find_transitions(clips: Sequence[Clip], metric: Optional[Metric] = None, rule: str = "relative",
                     relative_threshold: float = 1.0, percentile: float = 1.0, threshold: float = 0.0,
                     radius: int = 1, blend_half: int = 4, threads: int = 0) -> list[TransitionCandidate]:
    """Local minima under each clip pair's threshold whose blends fit. Releases the GIL."""

class GraphBuildSettings:
    rule: str  # relative, percentile or absolute
    relative_threshold: float
    percentile: float
    threshold: float
    radius: int
    blend_seconds: float
    slope_limit: int
    cap_per_pair: Optional[int]
    node_spacing_seconds: float
    bridges: bool
    bridge_blend_seconds: float
    bridge_limit: float
    bridges_per_island: int
    island_seconds: Optional[float]
    min_coverage: float
    threads: int
    def __init__(self) -> None: ...
    def validate(self) -> None: ...

class Graph:
    @property
    def clips(self) -> list[str]: ...
    @property
    def nodes(self) -> list[tuple[int, int]]:
        """(clip, frame) per node."""
    @property
    def edges(self) -> list[dict[str, Any]]: ...
    @property
    def transitions(self) -> list[dict[str, Any]]: ...
    @property
    def candidates(self) -> list[TransitionCandidate]: ...
    @property
    def settings(self) -> GraphBuildSettings: ...
    @property
    def coverage_percent(self) -> float: ...
    def to_json(self) -> str: ...
    def save(self, path: _Path) -> None: ...

def load_graph(path: _Path) -> Graph: ...
def build_graph(clips: Sequence[Clip], metric: Optional[Metric] = None,
                settings: Optional[GraphBuildSettings] = None, **kwargs: Any) -> Graph:
    """Keyword arguments set GraphBuildSettings' fields. Releases the GIL while it builds."""

class Walk:
    @property
    def motion(self) -> Clip: ...
    def log(self, graph: Graph) -> str:
        """What the walk played, as walk-log JSON."""

def synthesize(graph: Graph, clips: Optional[Sequence[Clip]] = None, seconds: float = 10.0, seed: int = 1,
               foot_lock: bool = True, graph_path: Optional[_Path] = None) -> Walk: ...

class Votes:
    @property
    def clips(self) -> list[str]: ...
    @property
    def trials(self) -> int: ...

def load_votes(path: _Path) -> Votes: ...
def distance_table(votes: Votes) -> npt.NDArray[np.float64]: ...

class FitResult:
    @property
    def metric(self) -> Metric: ...
    @property
    def measure(self) -> str: ...
    @property
    def loss(self) -> float: ...
    @property
    def spearman(self) -> float: ...
    @property
    def pearson(self) -> float: ...
    @property
    def log_likelihood(self) -> float: ...
    @property
    def cv_log_likelihood(self) -> float: ...
    @property
    def cv_spearman(self) -> float: ...

def fit(clips: Sequence[Clip], votes: Votes, measure: str = "abs", objective: str = "votes", rounds: int = 3,
        starts: int = 1000, folds: int = 5, seed: int = 1, threads: int = 0,
        base: Optional[Metric] = None) -> FitResult: ...
