"""ferret: reactive object finding, from Python.

The engine of Bouguerra's *A Reactive Approach for Object Finding in Real
World Environments* as a native package (Rust, PyO3). A robot bridge drives
it with three calls::

    import ferret

    engine = ferret.Engine(ferret.paper_domain(), "gas-bottle", seed=2)
    engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle", at=(1.0, 2.0))])
    while True:
        d = engine.next_decision()
        if d.kind == "check":          # execute d.robot_actions, then read
            engine.report(d, [d.answer(True)])
        elif d.kind == "explore":      # go to d.at, look around
            engine.report(d, [ferret.Coverage(d.sector, 1.0)])
        else:                          # found, accepted or failed
            break

``ferret.sim.run("gas-bottles", seed=7)`` runs one episode of the bundled
simulator. Every error is a ``ferret.FerretError``.
"""

from . import sim
from ._native import (
    UNDECIDED,
    Accepted,
    Belief,
    Candidate,
    Check,
    ConfigError,
    Coverage,
    Diagnostic,
    Domain,
    DomainError,
    Engine,
    EngineError,
    Explore,
    Failed,
    FerretError,
    Found,
    InternalError,
    LeftCandidate,
    ObjectPercept,
    Observation,
    RobotAction,
    RobotPose,
    ScenarioError,
    Sector,
    Undecided,
    __version__,
    paper_domain,
)

__all__ = [
    "UNDECIDED",
    "Accepted",
    "Belief",
    "Candidate",
    "Check",
    "ConfigError",
    "Coverage",
    "Diagnostic",
    "Domain",
    "DomainError",
    "Engine",
    "EngineError",
    "Explore",
    "Failed",
    "FerretError",
    "Found",
    "InternalError",
    "LeftCandidate",
    "ObjectPercept",
    "Observation",
    "RobotAction",
    "RobotPose",
    "ScenarioError",
    "Sector",
    "Undecided",
    "__version__",
    "paper_domain",
    "sim",
]
