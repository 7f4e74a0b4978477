"""Type stubs for spherode (the Python half re-exports the compiled `_spherode`)."""

import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, os.PathLike[str]]
SetLike = Union[Mapping[str, Any], Iterable[str]]

class SpherodeError(Exception):
    """Base class of spherode's own errors."""

class PipelineError(SpherodeError):
    """A pipeline, a `set` override, a stage name or a file it names is wrong."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    key: Optional[str]

class BlowUp(SpherodeError):
    """The simulation blew up at `step`, time `time` (s), particle index `particle`."""

    step: int
    time: float
    particle: int
    reason: str

class Pipeline:
    """A loaded pipeline with every default filled in."""

    @staticmethod
    def load(path: PathLike, set: Optional[SetLike] = None) -> Pipeline:
        """Reads a pipeline file and applies `set` overrides (`--set` keys)."""
    @staticmethod
    def from_ron(text: str, file: Optional[PathLike] = None) -> Pipeline:
        """Parses pipeline RON text."""
    def with_set(self, set: SetLike) -> Pipeline:
        """A copy with overrides applied."""
    def to_ron(self) -> str:
        """The pipeline as RON, as `spherode validate` prints it."""
    def validate(self) -> None:
        """Raises PipelineError unless the pipeline would run."""
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> Optional[str]: ...

Particles = Dict[str, np.ndarray]

class Simulation:
    """A run in memory, stepped with the GIL released."""

    def __init__(self, pipeline: Union[Pipeline, PathLike]) -> None: ...
    def step(self, n: int = 1) -> float:
        """Takes n steps; returns the simulated time."""
    def run(
        self,
        until: Optional[float] = None,
        every_frame: Optional[Callable[[Simulation], Any]] = None,
    ) -> int:
        """Steps to the pipeline's end (or `until`); returns the steps taken."""
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def running(self) -> bool: ...
    @property
    def pipeline(self) -> Pipeline: ...
    @property
    def particles(self) -> Particles:
        """position, velocity (N, 3) f32; density, pressure, mass (N,) f32; phase u8; id u32."""
    @property
    def metrics(self) -> Dict[str, Union[int, float]]:
        """The current state as a metrics.csv row."""
    @property
    def rows(self) -> List[Dict[str, Union[int, float]]]: ...
    @property
    def ms_per_step(self) -> Dict[str, float]: ...
    @property
    def counts(self) -> Dict[str, int]: ...
    def checkpoint(self, path: PathLike) -> str:
        """Writes checkpoint.json and pipeline.ron into the folder `path`."""
    @staticmethod
    def resume(path: PathLike, pipeline: Optional[Pipeline] = None) -> Simulation:
        """Continues a run saved by `checkpoint` or by `spherode run`."""
    def render(
        self,
        width: Optional[int] = None,
        height: Optional[int] = None,
        renderer: Optional[str] = None,
    ) -> npt.NDArray[np.uint8]:
        """The current frame as (H, W, 4) RGBA."""

def sample(
    mesh: Union[PathLike, Tuple[npt.ArrayLike, npt.ArrayLike]],
    n: int = 100_000,
    sampler: str = "alias",
    seed: int = 1,
    normals: str = "face",
    spacing: Optional[float] = None,
    params: Optional[str] = None,
) -> Dict[str, Optional[np.ndarray]]:
    """points (N, 3) f32, normals (N, 3) f32, triangle (N,) u32 or None."""

def render(
    points: npt.ArrayLike,
    normals: Optional[npt.ArrayLike] = None,
    colors: Optional[npt.ArrayLike] = None,
    width: int = 960,
    height: int = 540,
    camera: Optional[Mapping[str, Any]] = None,
    renderer: str = "splat",
    radius: Optional[float] = None,
) -> npt.NDArray[np.uint8]:
    """Points as splats; (H, W, 4) RGBA."""

def stages() -> List[Dict[str, str]]:
    """Every registered stage: kind, name, summary, origin."""

def load_plugin(path: PathLike) -> List[str]:
    """Loads a plugin library; returns the stage names it registered."""

def variants(vary: Mapping[str, Any]) -> List[Dict[str, Any]]:
    """The cartesian product of `vary`'s values."""

def sweep(
    pipeline: Union[Pipeline, PathLike],
    vary: Mapping[str, Any],
    client: Any = None,
    steps: Optional[int] = None,
    set: Optional[Mapping[str, Any]] = None,
    retries: int = 2,
) -> List[Dict[str, Any]]:
    """Every variant as an independent task (on a dask Client if given); one row each."""

def compare(
    pipeline: Union[Pipeline, PathLike],
    vary: Mapping[str, Any],
    steps: int = 100,
    set: Optional[Mapping[str, Any]] = None,
    repeat: int = 1,
) -> List[Dict[str, Any]]:
    """Simulation variants measured against the first, as `spherode compare` does."""

__all__: List[str]
