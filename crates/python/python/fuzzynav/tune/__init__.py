"""Controller tuning on Ray Tune: the pilot's membership functions searched,
its rules kept.

**What is searched.** Every input variable of the pilot's three rule bases
(tracing: A, D; avoidance: DF, DL, DR, DF2; weight: DF, DL, DR) gets one
*scale*: each break-point ``x`` of each of its sets moves to ``s·x``, clipped
to the variable's range. The sets keep their shapes, order and overlaps
(the design rules of thesis ch. 2 §5), the set-point stays where it is (0,
for every input), and ``s > 1`` widens the sets — "near" starts further
out — while ``s < 1`` narrows them. The left and right sonar inputs share
one scale (the robot is symmetric). Output sets (the thesis's printed
values) and every rule stay as they are. Seven numbers in all.

**Objective** (higher is better), over a batch of campaign scenes of each
training class and the BARN worlds of the training set::

    score = mean over classes (reached rate − penalty · collision rate)
            + barn_weight · 2 · BARN metric

(the BARN metric is at most 0.5, so ``2 ·`` puts it on the reached rate's
0…1 scale). A trial is scored in ``rungs`` batches of fresh seeds (the
running mean is reported after each), so that ASHA can stop poor trials
after the first one.

**Search.** Optuna's TPE sampler through Ray Tune's ``OptunaSearch``
(the hand-designed sets, all scales 1, as the first point), with the ASHA
scheduler stopping trials early. :func:`tune` returns the best trial that
ran every rung; :func:`write` writes its rule bases as a controller folder
(``controllers/tuned/NAME``), each file headed by a comment with the
search's settings and result; :func:`evaluate` scores any controller folder
on seeds and worlds of your choosing (``docs/tuning.md`` uses ones the
search never saw).

Command line: ``python -m fuzzynav.tune search --trials 32 --out
controllers/tuned/tpe`` and ``python -m fuzzynav.tune evaluate --controller
DIR``.
"""

from __future__ import annotations

import os
import tempfile
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import fuzzynav as _fz

__all__ = [
    "RULE_BASES",
    "Settings",
    "parameters",
    "scaled",
    "score",
    "evaluate",
    "tune",
    "write",
]

#: The pilot's rule bases, as files of a controller folder.
RULE_BASES = ("tracing", "avoidance", "weight")

def default_controllers() -> str:
    """The repository's ``controllers/`` folder, when run from a checkout."""
    here = os.path.dirname(os.path.abspath(__file__))
    for up in range(2, 7):
        cand = os.path.join(here, *[".."] * up, "controllers")
        if os.path.isfile(os.path.join(cand, "tracing.fcl")):
            return os.path.normpath(cand)
    return os.path.normpath(os.path.join(os.getcwd(), "controllers"))


@dataclass
class Settings:
    """Everything a search or an evaluation depends on (written into the
    tuned files' header, so a result says how it was made)."""

    #: Campaign classes scored.
    classes: Tuple[str, ...] = ("rooms", "open", "corridors", "shapes", "clutter", "moving", "barn")
    #: Scenes per class per rung.
    scenes: int = 16
    #: First campaign seed of rung 0 (rung k uses seed + k · scenes).
    seed: int = 1
    #: Batches of fresh scenes a full trial runs (ASHA's max_t).
    rungs: int = 3
    #: Folder of BARN world files (None: no BARN term).
    barn_dir: Optional[str] = None
    #: BARN worlds per rung (every `barn_stride`-th world from `barn_offset`).
    barn_worlds: int = 4
    barn_offset: int = 0
    barn_stride: int = 10
    barn_scale: float = 1.0
    barn_map: str = "unknown"
    #: Weight of a collision against a reached goal.
    penalty: float = 1.0
    #: Weight of the BARN term.
    barn_weight: float = 1.0
    #: Search range of every scale.
    low: float = 0.7
    high: float = 1.4
    #: Trials, sampler seed, trials at once.
    trials: int = 16
    search_seed: int = 1
    concurrent: int = 2
    #: The controllers scaled (None: the repository's controllers/).
    base: Optional[str] = None
    profile: str = "fuzzynav"

    def base_dir(self) -> str:
        return self.base or default_controllers()


def parameters(base: Optional[str] = None) -> List[str]:
    """The searched parameters' names, ``RULEBASE.VARIABLE`` per input; the
    left and right sonar inputs share one scale (``RULEBASE.DL+DR``), as the
    robot is symmetric and the hand-designed sets are."""
    base = base or default_controllers()
    names = []
    for rb in RULE_BASES:
        e = _fz.Engine.load(os.path.join(base, f"{rb}.fcl"))
        inputs = e.input_names
        for v in inputs:
            if v in ("DL", "DR") and "DL" in inputs and "DR" in inputs:
                if v == "DL":
                    names.append(f"{rb}.DL+DR")
            else:
                names.append(f"{rb}.{v}")
    return names


def _per_variable(scales: Dict[str, float]) -> Dict[str, float]:
    """``{"avoidance.DL+DR": s}`` as ``{"avoidance.DL": s, "avoidance.DR": s}``."""
    out = {}
    for k, v in scales.items():
        rb, _, names = k.partition(".")
        for n in names.split("+"):
            out[f"{rb}.{n}"] = v
    return out


def _scale_term(kind: str, params: List[float], s: float, lo: float, hi: float) -> List[float]:
    clip = lambda x: min(hi, max(lo, s * x))  # noqa: E731
    if kind == "Discrete":
        # (x, y) pairs: only the x move.
        return [clip(p) if i % 2 == 0 else p for i, p in enumerate(params)]
    if kind in ("Triangle", "Trapezoid", "Rectangle", "Ramp"):
        return [clip(p) for p in params]
    raise _fz.FuzzynavError(f"tune: cannot scale a {kind} term (only piecewise-linear sets)")


def scaled(scales: Dict[str, float], base: Optional[str] = None) -> Dict[str, str]:
    """The controllers of folder ``base`` with the input sets scaled by
    ``scales`` (``{"tracing.A": 1.1, …}``; a missing name keeps scale 1):
    a dict of FCL texts that :func:`fuzzynav.run`, :func:`fuzzynav.campaign`
    and the shards take as ``controllers``."""
    base = base or default_controllers()
    known = set(parameters(base))
    unknown = sorted(set(scales) - known)
    if unknown:
        raise _fz.FuzzynavError(
            f"tune: no parameter {', '.join(unknown)} (known: {', '.join(sorted(known))})"
        )
    scales = _per_variable(scales)
    texts = {"source": f"{base} (scaled)"}
    for rb in RULE_BASES:
        e = _fz.Engine.load(os.path.join(base, f"{rb}.fcl"))
        for v in e.inputs:
            s = float(scales.get(f"{rb}.{v['name']}", 1.0))
            if not (s > 0 and s < 10):
                raise _fz.FuzzynavError(f"tune: scale {s} of {rb}.{v['name']} is not in (0, 10)")
            for t in v["terms"]:
                new = _scale_term(t["kind"], t["parameters"], s, v["minimum"], v["maximum"])
                e.set_term(v["name"], t["name"], new)
        texts[rb] = e.to_text("fcl")
    return texts


def score(campaign: Dict[str, Any], barn: Optional[Dict[str, Any]], s: Settings) -> Dict[str, float]:
    """The objective's parts and total from a campaign result (as
    :func:`fuzzynav.campaign` returns) and a BARN result (or None)."""
    rates = []
    reached = collided = 0.0
    for r in campaign["reports"]:
        n = max(r["scenes"], 1)
        rr, cr = r["reached"] / n, r["scenes_with_collisions"] / n
        reached += rr
        collided += cr
        rates.append(rr - s.penalty * cr)
    k = max(len(rates), 1)
    out = {
        "reached": reached / k,
        "collision": collided / k,
        "barn_metric": barn["summary"]["metric"] if barn else 0.0,
        "barn_success": barn["summary"]["success"] if barn else 0.0,
    }
    out["score"] = sum(rates) / k + (s.barn_weight * 2 * out["barn_metric"] if barn else 0.0)
    return out


def _barn_worlds(s: Settings, rung: int, offset: Optional[int] = None) -> List[Tuple[str, str]]:
    if not s.barn_dir:
        return []
    every = _fz.barn_world_texts(s.barn_dir)
    start = (s.barn_offset if offset is None else offset) + rung * s.barn_worlds * s.barn_stride
    picked = every[start :: s.barn_stride][: s.barn_worlds]
    return picked


def _evaluate_rung(controllers: Any, s: Settings, rung: int, jobs: Optional[int]) -> Dict[str, float]:
    seed = s.seed + rung * s.scenes
    c = _fz.campaign(s.scenes, seed, list(s.classes), profile=s.profile,
                     controllers=controllers, jobs=jobs)
    barn = None
    worlds = _barn_worlds(s, rung)
    if worlds:
        runs = _fz.barn_shard(worlds, 0, len(worlds), scale=s.barn_scale, map=s.barn_map,
                              profile=s.profile, controllers=controllers, jobs=jobs)
        barn = {"summary": _fz.barn_summary(runs, scale=s.barn_scale, map=s.barn_map)}
    return score(c, barn, s)


def evaluate(controllers: Any, s: Settings, *, rungs: Optional[int] = None,
             jobs: Optional[int] = None) -> Dict[str, float]:
    """Score ``controllers`` (a folder, texts, or None for the built-in
    ones) with settings ``s`` over ``rungs`` batches (default ``s.rungs``):
    the mean of each part over the batches."""
    parts: List[Dict[str, float]] = [
        _evaluate_rung(controllers, s, k, jobs) for k in range(rungs or s.rungs)
    ]
    return {k: sum(p[k] for p in parts) / len(parts) for k in parts[0]}


def _trial(config: Dict[str, float], settings: Dict[str, Any]) -> None:
    from ray import train

    s = Settings(**settings)
    texts = scaled(config, s.base_dir())
    total: Dict[str, float] = {}
    for k in range(s.rungs):
        part = _evaluate_rung(texts, s, k, jobs=1)
        for key, v in part.items():
            total[key] = total.get(key, 0.0) + v
        train.report({key: v / (k + 1) for key, v in total.items()} | {"rungs": k + 1})


@dataclass
class Result:
    """The outcome of a search."""

    scales: Dict[str, float]
    metrics: Dict[str, float]
    baseline: Dict[str, float]
    trials: int
    stopped_early: int
    wall_s: float
    settings: Settings = field(default_factory=Settings)


#: What a trial reports, beside Ray's own bookkeeping.
_PARTS = ("score", "reached", "collision", "barn_metric", "barn_success", "rungs")


def _parts(metrics: Dict[str, Any]) -> Dict[str, float]:
    return {k: float(metrics[k]) for k in _PARTS if k in metrics}


def tune(s: Settings, *, address: Optional[str] = None, storage: Optional[str] = None) -> Result:
    """Search the scales with Optuna TPE through Ray Tune, ASHA stopping poor
    trials after a rung; the hand-designed sets (all scales 1) are the first
    trial. Returns the best trial that ran every rung, beside the baseline."""
    import ray
    from ray import train, tune as rtune
    from ray.tune.schedulers import ASHAScheduler
    from ray.tune.search.optuna import OptunaSearch
    import optuna

    names = parameters(s.base_dir())
    if s.trials < 1 or s.rungs < 1 or s.scenes < 1:
        raise _fz.FuzzynavError("tune: trials, rungs and scenes must be at least 1")
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    space = {n: rtune.uniform(s.low, s.high) for n in names}
    search = OptunaSearch(
        metric="score",
        mode="max",
        sampler=optuna.samplers.TPESampler(seed=s.search_seed),
        points_to_evaluate=[{n: 1.0 for n in names}],
    )
    scheduler = ASHAScheduler(
        metric="score", mode="max", time_attr="training_iteration",
        max_t=s.rungs, grace_period=1, reduction_factor=2,
    )
    storage = storage or tempfile.mkdtemp(prefix="fuzzynav-tune-")
    started = time.perf_counter()
    tuner = rtune.Tuner(
        rtune.with_parameters(_trial, settings=asdict(s)),
        param_space=space,
        tune_config=rtune.TuneConfig(
            search_alg=search,
            scheduler=scheduler,
            num_samples=s.trials,
            max_concurrent_trials=s.concurrent,
        ),
        run_config=train.RunConfig(storage_path=os.path.abspath(storage), name="fuzzynav", verbose=0),
    )
    grid = tuner.fit()
    wall_s = time.perf_counter() - started
    done = []
    stopped = 0
    baseline: Dict[str, float] = {}
    for r in grid:
        if r.error or not r.metrics:
            continue
        full = r.metrics.get("rungs", 0) >= s.rungs
        stopped += 0 if full else 1
        cfg = {n: float(r.config[n]) for n in names}
        if all(abs(v - 1.0) < 1e-12 for v in cfg.values()):
            baseline = _parts(r.metrics)
        if full:
            done.append((r.metrics["score"], cfg, r.metrics))
    if not done:
        raise _fz.FuzzynavError("tune: no trial ran every rung")
    best = max(done, key=lambda d: d[0])
    metrics = _parts(best[2])
    return Result(best[1], metrics, baseline, len(grid), stopped, wall_s, s)


def _header(result: Result, rb: str) -> str:
    s = result.settings
    fmt = lambda m: ", ".join(f"{k} {m[k]:.4f}" for k in ("score", "reached", "collision", "barn_metric") if k in m)  # noqa: E731
    scales = "\n".join(f"     {k} = {v:.4f}" for k, v in result.scales.items() if k.startswith(rb + "."))
    return (
        "(* =====================================================================\n"
        f"   The pilot's {rb.upper()} rule base, tuned by fuzzynav.tune (issue #19).\n"
        "   Rules: unchanged (the thesis's). Output sets: unchanged. Each input\n"
        "   set's break-points x were moved to s*x (clipped to the range), one\n"
        "   scale s per input variable; this rule base's scales:\n"
        f"{scales}\n"
        f"   Search: Optuna TPE (seed {s.search_seed}) through Ray Tune's OptunaSearch,\n"
        f"   ASHA (max_t {s.rungs} rungs, grace 1, reduction 2), {result.trials} trials\n"
        f"   ({result.stopped_early} stopped early), scales in [{s.low}, {s.high}], the\n"
        "   hand-designed sets (all scales 1) the first trial.\n"
        f"   Objective: mean over classes {', '.join(s.classes)} of\n"
        f"   (reached rate - {s.penalty} x collision rate) + {s.barn_weight} x 2 x BARN metric;\n"
        f"   {s.scenes} scenes per class per rung from campaign seed {s.seed} (rung k:\n"
        f"   seed + k*{s.scenes}); BARN: {s.barn_worlds} worlds per rung (every\n"
        f"   {s.barn_stride}th from {s.barn_offset}), scale {s.barn_scale}, {s.barn_map} map.\n"
        f"   Result (training scenes): {fmt(result.metrics)}\n"
        f"   Hand-designed, same scenes: {fmt(result.baseline) if result.baseline else 'n/a'}\n"
        f"   Wall time {result.wall_s:.0f} s. Held-out evaluation: docs/tuning.md.\n"
        "   ===================================================================== *)\n\n"
    )


def write(result: Result, out: str) -> List[str]:
    """Write the tuned rule bases to folder ``out`` (created), each file
    headed by a comment with the search's settings and result; returns the
    files written. The folder loads as ``--controller out``."""
    texts = scaled(result.scales, result.settings.base_dir())
    os.makedirs(out, exist_ok=True)
    written = []
    for rb in RULE_BASES:
        path = os.path.join(out, f"{rb}.fcl")
        with open(path, "w", encoding="utf-8") as f:
            f.write(_header(result, rb) + texts[rb])
        written.append(path)
    _fz.controller_texts(out)  # reads back: fails, named, if anything is off
    return written
