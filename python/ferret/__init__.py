"""ferret: reactive object finding, from Python.

The engine of Bouguerra's *A Reactive Approach for Object Finding in Real
World Environments* as a native package (Rust, PyO3). A robot bridge drives
it with three calls: ``perceive`` what the robot sees, ask
``next_decision``, execute it and ``report`` what came of it:

>>> import ferret
>>> engine = ferret.Engine(ferret.paper_domain(), "marked", seed=2)
>>> engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle", at=(1.0, 2.0))])
>>> check = engine.next_decision()
>>> check.kind, [str(a) for a in check.robot_actions]
('check', ['move-to(gb-1/l1)', 'look-at(gb-1)'])
>>> engine.report(check, [check.answer(True)])  # the mark is seen
True
>>> found = engine.next_decision()
>>> found.kind, found.object
('found', 'gb-1')

A decision's ``kind`` is ``check`` (execute ``robot_actions``, answer with
``check.answer(value)``), ``explore`` (go to ``at``, report a ``Coverage``),
or, once the search has ended, ``found``, ``accepted`` or ``failed``.
``ferret.sim.run("gas-bottles", seed=7)`` runs one episode of the bundled
simulator. ``ferret.Client`` runs the same search in a ``ferret serve``
process (its sessions have ``Engine``'s interface). Every error is a
``ferret.FerretError``.
"""

from . import client, sim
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
    Legs,
    ObjectPercept,
    Observation,
    PathCosts,
    RobotAction,
    RobotPose,
    ScenarioError,
    Sector,
    Undecided,
    __version__,
    paper_domain,
)
from .client import Client, ServerError

__all__ = [
    "UNDECIDED",
    "Accepted",
    "Belief",
    "Candidate",
    "Check",
    "Client",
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
    "Legs",
    "ObjectPercept",
    "Observation",
    "PathCosts",
    "RobotAction",
    "RobotPose",
    "ScenarioError",
    "Sector",
    "ServerError",
    "Undecided",
    "__version__",
    "client",
    "paper_domain",
    "sim",
]
