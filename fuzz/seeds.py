#!/usr/bin/env python3
"""Writes the seed corpus of every fuzz target into fuzz/corpus/TARGET/.

The seeds are the repository's own inputs, read where they live (never
copied by hand): the domain files, the fenced examples of the docs and the
README (```fer and ```fer-error for `domain`, ```toml for `scenario`,
```json for `instance`, ```jsonl for `calibrate_log`), the scenario files the simulator bundles, and
the requests of docs/protocol.md (its `→` lines) for `protocol`: each
alone, and all of them as one conversation.
The structure-aware targets (scenario_structured, engine_steps) start
from nothing: libFuzzer's own inputs are their descriptions.

It also writes a libFuzzer dictionary per text target, fuzz/corpus/TARGET.dict,
from the same seeds: the words and operators of the domain files, the keys
and section headers of the scenario files, the keys of the instance files.
Why: a mutation that inserts a whole keyword keeps more of the text valid.

Run from anywhere: python3 fuzz/seeds.py
"""

import hashlib
import pathlib
import re

FUZZ = pathlib.Path(__file__).resolve().parent
ROOT = FUZZ.parent
REQUEST = re.compile(r"^→ (.*)$", re.M)
FENCE = re.compile(r"^```([a-z-]+)\n(.*?)^```", re.M | re.S)
TARGETS = {
    "fer": "domain",
    "fer-error": "domain",
    "toml": "scenario",
    "json": "instance",
    "jsonl": "calibrate_log",
}


def seeds():
    """(target, text) for every seed in the repository."""
    for md in sorted([*ROOT.glob("docs/*.md"), ROOT / "README.md"]):
        for lang, text in FENCE.findall(md.read_text()):
            if lang in TARGETS:
                yield TARGETS[lang], text
    for fer in sorted(ROOT.glob("domains/*.fer")):
        yield "domain", fer.read_text()
    for toml in sorted(ROOT.glob("crates/*/scenarios/*.toml")):
        yield "scenario", toml.read_text()
    requests = REQUEST.findall((ROOT / "docs" / "protocol.md").read_text())
    for r in requests:
        yield "protocol", r + "\n"
    yield "protocol", "".join(r + "\n" for r in requests)


TOKENS = {
    # Identifiers (with `-` and `?`), numbers, two-character operators.
    "domain": re.compile(r"[?A-Za-z][A-Za-z0-9_-]*|[0-9]+(?:\.[0-9]+)?|:=|//"),
    # Keys before `=`, and [section] / [[array]] headers.
    "scenario": re.compile(r"^\s*(\[\[?[a-z.-]+\]\]?|[a-z-]+ =)", re.M),
    "instance": re.compile(r'"[a-z]+"'),
    # Keys and string values of the requests.
    "protocol": re.compile(r'"[a-z_-]+"'),
    # Keys and event names of the logs.
    "calibrate_log": re.compile(r'"[a-z_-]+"'),
}


def dictionary(target, texts):
    """The distinct tokens of `texts`, as libFuzzer dictionary lines."""
    words = sorted({w for t in texts for w in TOKENS[target].findall(t)})
    return "".join('"' + w.replace("\\", "\\\\").replace('"', '\\"') + '"\n' for w in words)


def main():
    counts = {}
    texts = {}
    for target, text in seeds():
        texts.setdefault(target, []).append(text)
        out = FUZZ / "corpus" / target
        out.mkdir(parents=True, exist_ok=True)
        data = text.encode()
        # Named by content, as libFuzzer names its own: rerunning adds nothing.
        (out / hashlib.sha1(data).hexdigest()).write_bytes(data)
        counts[target] = counts.get(target, 0) + 1
    for target, ts in texts.items():
        (FUZZ / "corpus" / f"{target}.dict").write_text(dictionary(target, ts))
    for target, n in sorted(counts.items()):
        print(f"{target}: {n} seeds in fuzz/corpus/{target}")


if __name__ == "__main__":
    main()
