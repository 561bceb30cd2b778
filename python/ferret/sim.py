"""ferret.sim: one episode of ferret's bundled simulator.

``run(scenario, *, seed=0, strategy=None, checks=None, target=None)``
takes a built-in name (``builtin_scenarios()``), a generated scenario
``WORKLOAD:SEED`` (``gen:3``, ``gen-noise:15``, ``gen-noise-harsh:15``) or a
scenario TOML path, runs it without the GIL, and returns a ``SimResult``
(outcome, answer, counts, and the records ``ferret run`` writes to
trace.jsonl, as dicts). Errors: ``ferret.ScenarioError``, ``ferret.ConfigError``.
"""

from ._native import SimResult, builtin_scenarios
from ._native import run as run

__all__ = ["SimResult", "builtin_scenarios", "run"]
