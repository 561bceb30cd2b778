"""The package's overhead: one decision + report through Python against the
Rust call (ferret-core's criterion bench `decision/fixed-costs`).

Both are timed here, interleaved on one engine: the Python loop, and the
same number of cycles inside Rust (`Engine._rust_cycles`). The engine and
the cycle are the bench's own: the domain of
crates/ferret-core/benches/engine.rs, N candidates with distinct beliefs,
trace off, `max_undecided` unbounded, and each cycle a `next_decision()`
answered undecided, so every iteration makes the same choice from the same
state. Compare with

    cargo bench -p ferret-core --bench engine -- 'decision/fixed-costs/paper/1000$'

Run against an optimised install (`pip install ./python`):

    python python/bench/overhead.py [--candidates 1000] [--strategy paper]
"""

import argparse
import statistics
import time

import ferret

DOMAIN = """
t0(?o : object){ robot-actions: (a0(?o)) }
t1(?o : object){ robot-actions: (a1(?o)) }
feature x0(?x : object) by t0(?x);
feature x1(?x : object) by t1(?x);
prior x0(?x) : 0.5;
prior x1(?x) : 0.7;
cost a0 = 1;
cost a1 = 2;
query q = find(object(?x)):(and <x0(?x)>, <x1(?x)>).
"""


def engine(n, strategy):
    e = ferret.Engine(
        ferret.Domain.parse(DOMAIN),
        "q",
        strategy=strategy,
        record_trace=False,
        max_undecided=2**32 - 1,
    )
    percepts = []
    for i in range(n):
        percepts.append(ferret.ObjectPercept(f"o{i}", "thing"))
        percepts.append(ferret.Belief("x0", [f"o{i}"], True, 0.05 + 0.9 * (i + 0.5) / n))
    e.perceive(percepts)
    return e


def cycle(e):
    c = e.next_decision()
    e.report(c, [c.answer(ferret.UNDECIDED)])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--candidates", type=int, default=1000)
    ap.add_argument("--strategy", default="paper")
    ap.add_argument("--iterations", type=int, default=20000)
    ap.add_argument("--samples", type=int, default=10)
    args = ap.parse_args()
    e = engine(args.candidates, args.strategy)
    cycle(e)
    python, rust = [], []
    # Interleaved samples, so that the machine's load weighs on both alike.
    for _ in range(args.samples):
        t = time.process_time()
        for _ in range(args.iterations):
            cycle(e)
        python.append((time.process_time() - t) / args.iterations)
        t = time.process_time()
        assert e._rust_cycles(args.iterations) == args.iterations
        rust.append((time.process_time() - t) / args.iterations)
    p, r = statistics.median(python), statistics.median(rust)
    print(
        f"decision + report, {args.candidates} candidates, {args.strategy}, "
        f"median of {args.samples} samples of {args.iterations} (CPU time): "
        f"Python {p * 1e6:.2f} us, Rust {r * 1e6:.2f} us, ratio {p / r:.2f}"
    )


if __name__ == "__main__":
    main()
