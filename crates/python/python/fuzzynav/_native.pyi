"""Type stubs of the extension module (re-exported by ``fuzzynav``)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike]
#: None (built-in rule bases), a controller folder, or controller_texts().
_Controllers = Union[None, _Path, Mapping[str, str]]
_Classes = Union[None, str, Sequence[str]]

class FuzzynavError(ValueError):
    """Bad input or a run that could not start; the library's message."""

class Engine:
    """A fuzzy inference engine (Mamdani, Larsen, Takagi-Sugeno, Tsukamoto)."""

    @staticmethod
    def load(path: _Path) -> "Engine":
        """Load a .fll, .fis or .fcl file (format from the extension)."""
    @staticmethod
    def from_text(text: str, format: str, source: str = "<string>") -> "Engine":
        """Read an engine from text in format "fll", "fis" or "fcl"."""
    def save(self, path: _Path) -> None:
        """Save in the format the extension names."""
    def to_text(self, format: str) -> str:
        """The engine as text in "fll", "fis" or "fcl", losslessly."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def kind(self) -> str:
        """"Mamdani", "Larsen", "TakagiSugeno", "Tsukamoto", "Hybrid", "Unknown"."""
    @property
    def input_names(self) -> List[str]:
        """Input names, in evaluate's column order."""
    @property
    def output_names(self) -> List[str]:
        """Output names, in evaluate's result column order."""
    @property
    def inputs(self) -> List[Dict[str, Any]]:
        """Name, minimum, maximum, enabled, lock_range, terms of each input."""
    @property
    def outputs(self) -> List[Dict[str, Any]]:
        """As inputs, plus defuzzifier and default_value."""
    @property
    def rules(self) -> List[Dict[str, Any]]:
        """Block, text, weight and enabled of every rule."""
    def set_term(
        self,
        variable: str,
        term: str,
        parameters: Sequence[float],
        height: Optional[float] = None,
    ) -> None:
        """Replace a term's parameters (same kind); rules are untouched."""
    def process(self, inputs: Mapping[str, float]) -> Dict[str, float]:
        """Evaluate once; every input must be given."""
    def evaluate(self, rows: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Evaluate every row of a 2-D array (GIL released); one column per output."""
    def reset(self) -> None:
        """Forget previous output values (lock_previous state)."""

class Scenario:
    """A validated scenario (arena, robot, obstacles, way-points, settings)."""

    @staticmethod
    def load(path: _Path) -> "Scenario": ...
    @staticmethod
    def from_toml(text: str, source: str = "<string>") -> "Scenario": ...
    @staticmethod
    def default() -> "Scenario":
        """The built-in thesis fig. 24 scenario."""
    @staticmethod
    def campaign(seed: int, class_: str = "rooms") -> "Scenario":
        """Scene `seed` of a campaign class."""
    @property
    def name(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def start(self) -> Tuple[float, float, float]: ...
    @property
    def waypoints(self) -> List[Tuple[float, float]]: ...
    @property
    def arena(self) -> Tuple[float, float]: ...

def run(
    scenario: Optional[Scenario] = None,
    *,
    profile: Optional[str] = None,
    controllers: _Controllers = None,
    seed: Optional[int] = None,
    max_time: Optional[float] = None,
    guard: bool = True,
    record: bool = True,
) -> Dict[str, Any]:
    """One mission: {"summary": dict, "trajectory": {column: array}}."""

def campaign(
    n: int = 100,
    seed: int = 1,
    classes: _Classes = None,
    *,
    profile: str = "fuzzynav",
    controllers: _Controllers = None,
    guard: bool = True,
    jobs: Optional[int] = None,
) -> Dict[str, List[Dict[str, Any]]]:
    """{"scenes": [...], "reports": [...], "classes": [...]} as fuzzynav campaign."""

def campaign_shard(
    class_: str,
    seed: int,
    start: int,
    stop: int,
    *,
    profile: str = "fuzzynav",
    controllers: _Controllers = None,
    guard: bool = True,
    jobs: Optional[int] = None,
) -> List[Dict[str, Any]]:
    """Scenes start..stop-1 of a campaign: one shard."""

def campaign_report(
    seed: int, scenes: List[Dict[str, Any]], wall_s: float
) -> Dict[str, List[Dict[str, Any]]]:
    """Merge shards' per-scene results as campaign() returns them."""

def class_names() -> List[str]:
    """Every scene class, in --class all order."""

def barn(
    dir: _Path,
    *,
    scale: float = 1.0,
    map: str = "known",
    runs: int = 1,
    seed: int = 1,
    sample: Optional[int] = None,
    profile: str = "fuzzynav",
    controllers: _Controllers = None,
    jobs: Optional[int] = None,
) -> Dict[str, Any]:
    """The BARN bench: {"summary", "wall_s", "runs"} as bench barn --json."""

def barn_world_texts(dir: _Path, sample: Optional[int] = None) -> List[Tuple[str, str]]:
    """The (name, JSON text) of each world a bench with `sample` runs."""

def barn_shard(
    worlds: Sequence[Tuple[str, str]],
    start: int,
    stop: int,
    *,
    scale: float = 1.0,
    map: str = "known",
    runs: int = 1,
    seed: int = 1,
    profile: str = "fuzzynav",
    controllers: _Controllers = None,
    jobs: Optional[int] = None,
) -> List[Dict[str, Any]]:
    """Jobs start..stop-1 (run r of world w is job w*runs + r): one shard."""

def barn_summary(
    runs: List[Dict[str, Any]], *, scale: float = 1.0, map: str = "known"
) -> Dict[str, Any]:
    """Score runs as the BARN Challenge does."""

def controller_texts(path: _Path) -> Dict[str, str]:
    """A controller folder's three FCL texts, checked, for remote workers."""
