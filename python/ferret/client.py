"""ferret.Client: the search run by a ``ferret serve`` process.

A robot stack that keeps the search in its own process (to share it, to
isolate it, to restart one without the other) talks to ``ferret serve``
over the serve protocol (docs/protocol.md: JSON-RPC 2.0, one message per
line). ``Client.open`` returns a ``Session`` with the interface of
``ferret.Engine``, taking the same percepts and returning the same native
decision, candidate and exception classes, so switching is one line::

    engine = ferret.Engine(domain, "marked", seed=2)        # in-process
    engine = client.open(domain, "marked", seed=2)          # served

Errors the server reports raise what the in-process engine raises
(``EngineError`` with ``.kind``, ``DomainError`` with ``.diagnostics``,
``ConfigError`` with ``.setting``, ``InternalError``); the protocol's own
(unknown session, a limit hit, a bad message) and the transport's (the
server died, a reply timed out) raise ``ServerError``. Every error from
the server also carries the reply's ``.code`` and ``.data``.
"""

from __future__ import annotations

import copy
import itertools
import json
import os
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import warnings
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

from . import _native
from ._native import (
    UNDECIDED,
    Belief,
    Check,
    ConfigError,
    Coverage,
    Domain,
    DomainError,
    EngineError,
    Explore,
    FerretError,
    InternalError,
    Legs,
    ObjectPercept,
    Observation,
    PathCosts,
    RobotPose,
    Sector,
)
from ._transport import PipeTransport, SocketTransport, Transport

__all__ = ["DEFAULT_PORT", "DEFAULT_TIMEOUT", "Client", "ServerError", "Session"]

#: The port ``ferret serve --listen`` uses by default.
DEFAULT_PORT = 7347
#: Seconds a call waits for its reply before raising ``ServerError``.
DEFAULT_TIMEOUT = 30.0

# The percept classes a session sends, in the order the in-process
# engine's TypeError names them.
_PERCEPTS = (ObjectPercept, Sector, RobotPose, Observation, Coverage, PathCosts, Legs, Belief)


class ServerError(FerretError):
    """An error of the serve protocol or of the transport, not of the search.

    ``.code`` is the JSON-RPC error code (-32003 unknown session, -32004 a
    limit hit, -32600 / -32602 / -32700 a bad message, ...), or None for a
    transport failure; ``.data`` the reply's ``data`` (``data["kind"]``
    names the error: ``session``, ``limit``, ``params``, ..., or
    ``transport`` / ``timeout`` / ``closed`` on the client's side; a limit
    names itself in ``data["limit"]`` with ``data["max"]``).
    """

    def __init__(
        self, message: str, code: Optional[int] = None, data: Optional[Mapping[str, Any]] = None
    ) -> None:
        super().__init__(message)
        self.code = code
        self.data = dict(data or {})


def _from_reply(error: Mapping[str, Any]) -> FerretError:
    """The exception an error reply stands for (what in-process raises)."""
    code = error.get("code")
    message = str(error.get("message", ""))
    data = error.get("data") or {}
    exc: FerretError
    if code == -32001 or (code == -32006 and "engine_kind" in data):
        # A refusal of the engine; the server files a refused engine build
        # under config, the in-process Engine() raises EngineError for it.
        exc = EngineError(message)
        exc.kind = data.get("engine_kind")
        exc.percept_index = data.get("percept_index")
        exc.action = data.get("action")
    elif code == -32002:
        exc = DomainError(data.get("rendered") or message)
        exc.diagnostics = _native._served_diagnostics(data.get("diagnostics", []))
    elif code == -32006:
        exc = ConfigError(message)
        exc.setting = data.get("setting")
    elif code == -32603:
        exc = InternalError(message)
    else:
        return ServerError(message, code, data)
    exc.code = code
    exc.data = dict(data)
    return exc


class Client:
    """A connection to one ``ferret serve``: ``Client.connect`` (TCP) or
    ``Client.spawn`` (a child ``ferret serve --stdio``); a context manager.

    Calls on one client are serialised (a lock), so its sessions may be
    used from several threads, one call at a time. A reply that does not
    come within ``timeout`` seconds, or a server that goes away, raises
    ``ServerError`` and leaves the client closed (later calls raise it
    again): the ids of a stream that lost a reply cannot be trusted.
    """

    def __init__(self, transport: Transport, timeout: float, description: str) -> None:
        """Private: use ``Client.connect`` or ``Client.spawn``."""
        self._transport = transport
        self._timeout = timeout
        self._description = description
        self._ids = itertools.count(1)
        self._lock = threading.Lock()
        self._broken: Optional[ServerError] = None

    @classmethod
    def connect(
        cls,
        host: str = "127.0.0.1",
        port: int = DEFAULT_PORT,
        *,
        token: Optional[str] = None,
        timeout: float = DEFAULT_TIMEOUT,
    ) -> "Client":
        """Connects to ``ferret serve --listen HOST:PORT``; sends ``token``
        first (``auth``) when given (a server beyond loopback needs it)."""
        try:
            sock = socket.create_connection((host, port), timeout=timeout)
        except OSError as e:
            raise ServerError(
                f"cannot connect to ferret serve at {host}:{port}: {e}", None, {"kind": "transport"}
            ) from e
        # Why: one small message per call; Nagle would hold each one back.
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        client = cls(SocketTransport(sock), timeout, f"{host}:{port}")
        if token is not None:
            try:
                client.call("auth", {"token": token})
            except BaseException:
                client.close()
                raise
        return client

    @classmethod
    def spawn(
        cls,
        binary: Union[str, os.PathLike, None] = None,
        *,
        args: Sequence[str] = (),
        timeout: float = DEFAULT_TIMEOUT,
    ) -> "Client":
        """Starts ``ferret serve --stdio`` (plus ``args``, e.g. limits) as a
        child process and talks to it over its stdin / stdout. ``binary``
        is the ``ferret`` executable; None: ``$FERRET_BIN``, else ``ferret``
        on PATH. The child ends when the client closes."""
        path = binary
        if path is None:
            path = os.environ.get("FERRET_BIN") or shutil.which("ferret")
        if path is None:
            raise ServerError(
                "no ferret binary: pass binary=..., set FERRET_BIN, or put ferret on PATH",
                None,
                {"kind": "transport"},
            )
        stderr = tempfile.TemporaryFile()
        try:
            process = subprocess.Popen(
                [os.fspath(path), "serve", "--stdio", *args],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=stderr,
            )
        except OSError as e:
            stderr.close()
            raise ServerError(
                f"cannot start {os.fspath(path)} serve --stdio: {e}", None, {"kind": "transport"}
            ) from e
        return cls(PipeTransport(process, stderr), timeout, f"{os.fspath(path)} serve --stdio")

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._broken is not None else "open"
        return f"Client({self._description!r}, {state})"

    @property
    def process(self) -> Optional[subprocess.Popen]:
        """The ``ferret serve --stdio`` child of ``Client.spawn`` (to
        supervise it), None for ``Client.connect``."""
        return getattr(self._transport, "process", None)

    @property
    def closed(self) -> bool:
        """Whether the client is closed (by ``close`` or a transport failure)."""
        return self._broken is not None

    def close(self) -> None:
        """Closes the connection; the server closes its sessions. Idempotent."""
        with self._lock:
            if self._broken is None:
                self._broken = ServerError("the client is closed", None, {"kind": "closed"})
                self._transport.close()

    def call(self, method: str, params: Optional[Mapping[str, Any]] = None) -> Any:
        """Sends one request and returns its ``result``; raises the error of
        an error reply (see the module's doc). The methods without a
        wrapper (``explain``) are reached this way."""
        with self._lock:
            if self._broken is not None:
                raise ServerError(str(self._broken), self._broken.code, self._broken.data)
            request_id = next(self._ids)
            request = {"jsonrpc": "2.0", "id": request_id, "method": method}
            if params is not None:
                request["params"] = params
            try:
                line = json.dumps(request, allow_nan=False, separators=(",", ":"))
            except ValueError as e:
                # Nothing was sent: the connection is still usable.
                raise ServerError(
                    f"{method}: the request cannot be written as JSON ({e}): "
                    "NaN and infinity have no JSON form",
                    None,
                    {"kind": "encode"},
                ) from None
            deadline = time.monotonic() + self._timeout
            try:
                self._transport.send(line.encode() + b"\n", deadline)
                reply = json.loads(self._transport.readline(deadline))
            except (EOFError, BrokenPipeError, ConnectionError) as err:
                why = f" ({err})" if str(err) else ""
                e = ServerError(
                    f"{method}: {self._transport.describe_end()}{why}", None, {"kind": "transport"}
                )
                self._fail(e)
                raise e from None
            except (socket.timeout, TimeoutError):
                e = ServerError(
                    f"{method}: no reply from {self._description} within {self._timeout} s",
                    None,
                    {"kind": "timeout"},
                )
                self._fail(e)
                raise e from None
            except (OSError, ValueError) as err:
                e = ServerError(f"{method}: {err}", None, {"kind": "transport"})
                self._fail(e)
                raise e from None
        # An error about a line the server could not read as a request (too
        # long, say) has id null; one request is in flight, so it is this one's.
        answered = isinstance(reply, dict) and (
            reply.get("id") == request_id or (reply.get("id") is None and "error" in reply)
        )
        if not answered:
            e = ServerError(
                f"{method}: the reply does not answer request {request_id}: {reply!r:.200}",
                None,
                {"kind": "transport"},
            )
            with self._lock:
                self._fail(e)
            raise e
        if "error" in reply:
            raise _from_reply(reply["error"])
        return reply.get("result")

    def _fail(self, e: ServerError) -> None:
        if self._broken is None:
            self._broken = e
            self._transport.close()

    def status(self) -> dict[str, Any]:
        """The server's ``status``: version, protocol, sessions, connections,
        uptime_s and limits, as a dict."""
        return self.call("status", {})

    def open(
        self,
        domain: Domain,
        query: str,
        *,
        seed: int = 0,
        strategy: Optional[str] = None,
        checks: str = "bayes",
        target: Optional[str] = None,
        max_undecided: Optional[int] = None,
        record_trace: bool = True,
        engine: Optional[Mapping[str, float]] = None,
        log: bool = False,
    ) -> "Session":
        """Opens a served search, with ``ferret.Engine``'s arguments (and the
        same defaults); ``engine`` sets further keys of ``ferret run
        --engine`` (``{"accept-answer": 0.9}``), ``log`` asks the server to
        log the session (it needs ``--log-dir``)."""
        if not isinstance(domain, Domain):
            raise TypeError(f"domain: expected a ferret.Domain, not {type(domain).__name__}")
        keys = dict(engine or {})
        if max_undecided is not None:
            keys["max-undecided"] = max_undecided
        params: dict[str, Any] = {
            "domain": {"text": domain.text},
            "query": query,
            "seed": seed,
            "strategy": strategy,
            "checks": checks,
            "target": target,
            "trace": record_trace,
        }
        if keys:
            params["engine"] = keys
        if log:
            params["log"] = True
        opened = self.call("open", params)
        return Session(
            self,
            opened["session"],
            opened["query"],
            opened["strategy"],
            opened.get("default_why"),
        )


def _percept(p: object) -> dict[str, Any]:
    """The protocol's PERCEPT of a percept object, from its attributes."""
    if isinstance(p, ObjectPercept):
        d: dict[str, Any] = {"type": "object", "id": p.id, "cls": p.cls}
        if p.at is not None:
            d["at"] = list(p.at)
        if p.properties:
            d["properties"] = dict(p.properties)
        if p.viewpoints is not None:
            d["viewpoints"] = [list(v) for v in p.viewpoints]
        return d
    if isinstance(p, Sector):
        d = {"type": "sector", "name": p.name}
        if p.at is not None:
            d["at"] = list(p.at)
        return d
    if isinstance(p, RobotPose):
        return {"type": "robot", "at": [p.x, p.y]}
    if isinstance(p, Observation):
        value = None if p.value is UNDECIDED else p.value
        return {"type": "observation", "feature": p.feature, "args": p.args, "value": value}
    if isinstance(p, Coverage):
        return {"type": "coverage", "sector": p.sector, "coverage": p.coverage}
    if isinstance(p, PathCosts):
        d = {"type": "paths", "from": list(p.from_)}
        for field in ("locations", "objects", "sectors"):
            if getattr(p, field):
                d[field] = dict(getattr(p, field))
        return d
    if isinstance(p, Legs):
        return {
            "type": "legs",
            "legs": [
                {"from": {fk: fname}, "to": {tk: tname}, "cost": cost}
                for (fk, fname), (tk, tname), cost in p.legs
            ],
        }
    if isinstance(p, Belief):
        return {"type": "belief", "feature": p.feature, "args": p.args, "value": p.value, "p": p.p}
    raise TypeError(
        "expected ObjectPercept, Sector, RobotPose, Observation, Coverage, PathCosts, Legs or Belief, "
        f"not {type(p).__name__}"
    )


def _percepts(items: object) -> list[dict[str, Any]]:
    """The PERCEPTs of an iterable of percepts, refused as ``Engine`` refuses
    them (a TypeError naming the item)."""
    if isinstance(items, (str, *_PERCEPTS)):
        raise TypeError("percepts: expected a list of percepts (wrap a single percept in [ ])")
    try:
        iterator = iter(items)  # type: ignore[call-overload]
    except TypeError:
        raise TypeError("percepts: expected an iterable of percepts") from None
    out = []
    for i, item in enumerate(iterator):
        try:
            out.append(_percept(item))
        except TypeError as e:
            raise TypeError(f"percept {i}: {e}") from None
    return out


def _action_id(action: object) -> int:
    if isinstance(action, (Check, Explore)):
        return action.action
    if isinstance(action, int) and not isinstance(action, bool) and 0 <= action < 2**32:
        return action
    raise TypeError(
        "action: expected an action id (a non-negative int) or the Check / Explore to report on"
    )


class Session:
    """One served search, with the interface of ``ferret.Engine``:
    ``perceive``, ``next_decision``, ``report``, ``pending``,
    ``candidates``, ``trace``, ``trace_json_lines``, ``strategy``,
    ``default_why``, ``observations``, ``evaluations``; plus ``close`` (also on leaving a
    ``with`` block) and ``explain``. Made by ``Client.open``.
    """

    def __init__(
        self,
        client: Client,
        handle: str,
        query: str,
        strategy: str,
        default_why: Optional[str] = None,
    ) -> None:
        """Private: ``Client.open`` makes sessions."""
        self._client = client
        self._handle = handle
        self._query = query
        self._strategy = strategy
        self._default_why = default_why
        # The kind of each action this session was asked to do, so that a
        # report's `null` reads as UNDECIDED after a check, None after an
        # exploration (as Engine.report returns them).
        self._kinds: dict[int, str] = {}
        self._trace: list[dict[str, Any]] = []
        self._trace_next = 0
        self._closed = False

    def __enter__(self) -> "Session":
        return self

    def __exit__(self, *exc: object) -> None:
        if not self._client.closed:
            self.close()

    def __repr__(self) -> str:
        return f"Session({self._handle!r}, query={self._query!r}, strategy={self._strategy!r})"

    @property
    def session(self) -> str:
        """The server's handle of the session (e.g. ``"s1"``)."""
        return self._handle

    def _call(self, method: str, **params: Any) -> Any:
        return self._client.call(method, {"session": self._handle, **params})

    def _decision(self, wire: Mapping[str, Any]) -> Any:
        if "action" in wire:
            self._kinds = {wire["action"]: wire["kind"]}
        return _native._served_decision(wire)

    def perceive(self, percepts: Iterable[object]) -> None:
        """Records percepts; on an ``EngineError`` none is applied."""
        self._call("perceive", percepts=_percepts(percepts))

    def next_decision(self) -> Any:
        """What to do next: a ``Check`` or ``Explore`` to execute and report,
        or ``Found``, ``Accepted``, ``Failed`` once the search has ended."""
        return self._decision(self._call("next_decision"))

    def report(self, action: object, percepts: Optional[Iterable[object]] = None) -> Any:
        """Closes the pending action (its id, or the Check / Explore) with
        the percepts it produced; returns ``True``, ``False`` or ``UNDECIDED``
        after a check, None after an exploration."""
        action_id = _action_id(action)
        wire = _percepts(percepts) if percepts is not None else []
        if action_id not in self._kinds:
            self.pending()  # learns the pending action's kind
        result = self._call("report", action=action_id, percepts=wire)["result"]
        kind = self._kinds.pop(action_id, None)
        if result is None and kind == "check":
            return UNDECIDED
        return result

    def pending(self) -> Any:
        """The pending decision (a Check or Explore awaiting its report), or None."""
        wire = self.explain()["pending"]
        return None if wire is None else self._decision(wire)

    def candidates(self) -> list[Any]:
        """Every object that became a candidate, in perception order."""
        return _native._served_candidates(self._call("candidates"))

    def trace(self) -> list[dict[str, Any]]:
        """The trace so far as a list of dicts (the engine's JSON-lines
        records); fetched from where the last call stopped. The server holds
        a session's last ``max_trace_records`` records: records it dropped
        before they were fetched are missing here, with a ``RuntimeWarning``
        saying which."""
        since = self._trace_next
        got = self._call("trace", since=since)
        if got["first"] > since:
            warnings.warn(
                f"session {self._handle}: the server dropped trace records "
                f"{since}..{got['first'] - 1} before they were fetched "
                "(its max_trace_records); call trace() more often",
                RuntimeWarning,
                stacklevel=2,
            )
        self._trace.extend(got["records"])
        self._trace_next = got["next"]
        return copy.deepcopy(self._trace)

    def trace_json_lines(self) -> str:
        """The trace so far as JSON lines, each ending in a newline. The
        records equal the in-process ones as JSON; their keys come sorted."""
        return "".join(
            json.dumps(r, separators=(",", ":"), ensure_ascii=False) + "\n" for r in self.trace()
        )

    def explain(self) -> dict[str, Any]:
        """The server's ``explain``: query (printed), strategy, checks,
        target, pending, candidates, observations, evaluations (JSON)."""
        return self._call("explain")

    @property
    def strategy(self) -> str:
        """The selection criterion's name."""
        return self._strategy

    @property
    def default_why(self) -> Optional[str]:
        """Why the strategy is the engine's default (None when one was named)."""
        return self._default_why

    @property
    def observations(self) -> int:
        """Checks reported so far."""
        return self.explain()["observations"]

    @property
    def evaluations(self) -> int:
        """Node evaluations so far, all candidates together."""
        return self.explain()["evaluations"]

    def close(self) -> None:
        """Closes the session on the server (again: nothing); later calls on
        it raise ``ServerError`` (code -32003)."""
        if not self._closed:
            self._call("close")
            self._closed = True
