"""Campaigns and the BARN bench on Ray: the scenes (or BARN runs) split into
contiguous shards, each a Ray task that runs its range through the Rust
runner (:func:`fuzzynav.campaign_shard`, :func:`fuzzynav.barn_shard`), the
results merged in Rust (:func:`fuzzynav.campaign_report`,
:func:`fuzzynav.barn_summary`).

Scene ``i`` of campaign seed ``S`` is scene seed ``S + i`` and a pure
function of its class and seed, so the merged per-scene results are those
of ``fuzzynav campaign`` on one machine, whatever the split.

``address=None`` starts (or joins) a local Ray; ``address="ray://host:10001"``
or ``"auto"`` runs on a cluster whose workers have ``fuzzynav`` installed
(see ``docs/scale.md``). Shards carry the controllers' FCL texts and the
BARN worlds' JSON texts, so workers need no copy of the repository.

Command line: ``python -m fuzzynav.ray campaign --n 1000 --seed 1 --class
all`` and ``python -m fuzzynav.ray barn DIR``; both print JSON.
"""

from __future__ import annotations

import os
import time
from typing import Any, Dict, List, Optional, Sequence, Union

import ray as _ray

import fuzzynav as _fz

__all__ = ["campaign", "barn", "connect", "split"]


def connect(address: Optional[str] = None, **init: Any) -> None:
    """Join the Ray at ``address`` (None: a local one) unless connected."""
    if not _ray.is_initialized():
        _ray.init(address=address, **init)


def split(total: int, shards: int) -> List[range]:
    """``range(total)`` cut into ``shards`` contiguous, nearly equal ranges."""
    if total < 0 or shards < 1:
        raise _fz.FuzzynavError(f"cannot split {total} items into {shards} shards")
    shards = min(shards, max(total, 1))
    edges = [total * k // shards for k in range(shards + 1)]
    return [range(a, b) for a, b in zip(edges, edges[1:]) if b > a]


def _shard_count(total: int, shards: Optional[int]) -> int:
    if shards is not None:
        return shards
    cpus = int(_ray.cluster_resources().get("CPU", 1))
    return max(1, min(total, 4 * cpus))


def _controllers(controllers: Any) -> Any:
    # A folder is read here, once, so workers elsewhere get its texts.
    if controllers is None or isinstance(controllers, dict):
        return controllers
    return _fz.controller_texts(os.fspath(controllers))


@_ray.remote(num_cpus=1)
def _campaign_task(class_, seed, start, stop, profile, controllers, guard):
    return _fz.campaign_shard(
        class_, seed, start, stop, profile=profile, controllers=controllers,
        guard=guard, jobs=1,
    )


@_ray.remote(num_cpus=1)
def _barn_task(worlds, start, stop, scale, map, runs, seed, profile, controllers):
    return _fz.barn_shard(
        worlds, start, stop, scale=scale, map=map, runs=runs, seed=seed,
        profile=profile, controllers=controllers, jobs=1,
    )


def _class_list(classes: Union[None, str, Sequence[str]]) -> List[str]:
    if classes is None:
        return ["rooms"]
    text = classes if isinstance(classes, str) else ",".join(classes)
    names = [c.strip() for c in text.split(",") if c.strip()]
    if names == ["all"]:
        return _fz.class_names()
    known = set(_fz.class_names())
    for c in names:
        if c not in known:
            raise _fz.FuzzynavError(
                f"classes: unknown scene class `{c}` (known: {', '.join(_fz.class_names())}, all)"
            )
    if not names:
        raise _fz.FuzzynavError("classes: no class named")
    return names


def campaign(
    n: int,
    seed: int = 1,
    classes: Union[None, str, Sequence[str]] = None,
    address: Optional[str] = None,
    *,
    shards: Optional[int] = None,
    profile: str = "fuzzynav",
    controllers: Any = None,
    guard: bool = True,
) -> Dict[str, List[Dict[str, Any]]]:
    """A campaign of ``n`` scenes per class from ``seed`` on Ray, split into
    ``shards`` tasks per class (None: four per cluster CPU, at most ``n``).
    Returns what :func:`fuzzynav.campaign` returns, with the same per-scene
    results; ``wall_s`` is the distributed run's wall-clock time."""
    if n < 1:
        raise _fz.FuzzynavError("n: a campaign needs at least 1 scene")
    names = _class_list(classes)
    connect(address)
    texts = _controllers(controllers)
    started = time.perf_counter()
    pending = []
    for c in names:
        for r in split(n, _shard_count(n, shards)):
            pending.append(
                (c, _campaign_task.remote(c, seed, r.start, r.stop, profile, texts, guard))
            )
    parts: Dict[str, List[Dict[str, Any]]] = {c: [] for c in names}
    for c, ref in pending:
        parts[c].extend(_ray.get(ref))
    wall_s = time.perf_counter() - started
    merged: Dict[str, List[Dict[str, Any]]] = {"scenes": [], "reports": [], "classes": []}
    for c in names:
        one = _fz.campaign_report(seed, parts[c], wall_s)
        for k in merged:
            merged[k].extend(one[k])
    return merged


def barn(
    dir: Union[str, os.PathLike],
    address: Optional[str] = None,
    *,
    shards: Optional[int] = None,
    scale: float = 1.0,
    map: str = "known",
    runs: int = 1,
    seed: int = 1,
    sample: Optional[int] = None,
    profile: str = "fuzzynav",
    controllers: Any = None,
) -> Dict[str, Any]:
    """The BARN bench of folder ``dir`` on Ray: its runs (``runs`` per world)
    split into ``shards`` contiguous tasks. Returns what :func:`fuzzynav.barn`
    returns (``summary``, ``wall_s``, ``runs``), with the same runs."""
    if runs < 1:
        raise _fz.FuzzynavError("runs: at least 1 run per world")
    worlds = _fz.barn_world_texts(os.fspath(dir), sample)
    connect(address)
    texts = _controllers(controllers)
    jobs = len(worlds) * runs
    started = time.perf_counter()
    worlds_ref = _ray.put(worlds)
    refs = [
        _barn_task.remote(worlds_ref, r.start, r.stop, scale, map, runs, seed, profile, texts)
        for r in split(jobs, _shard_count(jobs, shards))
    ]
    done: List[Dict[str, Any]] = []
    for ref in refs:
        done.extend(_ray.get(ref))
    wall_s = time.perf_counter() - started
    return {
        "summary": _fz.barn_summary(done, scale=scale, map=map),
        "wall_s": wall_s,
        "runs": done,
    }
