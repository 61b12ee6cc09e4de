"""fuzzynav: fuzzy-logic mobile-robot navigation (M. Hunt, 1998) from Python.

The Rust library behind the ``fuzzynav`` command line, as a Python package:

- :class:`Engine` — a fuzzy engine read from ``.fll``, ``.fis`` or ``.fcl``;
  ``process`` one dict of inputs, or ``evaluate`` a NumPy array of rows in
  one Rust loop with the GIL released.
- :class:`Scenario` and :func:`run` — one mission end to end (planner,
  simulated Tag robot, navigator and fuzzy pilot), its summary and its
  trajectory as NumPy columns.
- :func:`campaign` — many random scenes, as ``fuzzynav campaign`` runs them.
- :func:`barn` — the BARN benchmark's worlds, as ``fuzzynav bench barn``.
- :mod:`fuzzynav.ray` — campaigns and the BARN bench split into Ray tasks;
  :mod:`fuzzynav.tune` — the pilot's membership functions searched with
  Ray Tune.

Every error is a :class:`FuzzynavError` (a ``ValueError``) whose message is
the library's, with ``file:line:column`` where the problem is in a file.
"""

from ._native import (
    Engine,
    FuzzynavError,
    Scenario,
    __version__,
    barn,
    barn_shard,
    barn_summary,
    barn_world_texts,
    campaign,
    campaign_report,
    campaign_shard,
    class_names,
    controller_texts,
    run,
)

__all__ = [
    "Engine",
    "FuzzynavError",
    "Scenario",
    "__version__",
    "barn",
    "barn_shard",
    "barn_summary",
    "barn_world_texts",
    "campaign",
    "campaign_report",
    "campaign_shard",
    "class_names",
    "controller_texts",
    "run",
]
