"""Success and mean actions of ferret and the baseline over N seeds.

    python measure.py --seeds 500            # every task, with and without failures
    python measure.py --seeds 50 --task test-world-apple --driver ferret

Drivers: ferret, the baseline, and ferret without the where-prior
(ferret-nearest). Each row: task, driver, success probability of every pyrobosim action
(1.0 = no failures), episodes, success rate, mean navigations, opens,
detects and their total per episode.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import robosim_baseline as baseline  # noqa: E402
import robosim_homes as homes  # noqa: E402
import robosim_tasks as tasks  # noqa: E402

DRIVERS = {
    "ferret": tasks.run_ferret,
    "baseline": baseline.run_baseline,
    # ferret without the where-prior: how much of the gain is the prior's.
    "ferret-nearest": lambda task, seed, p: tasks.run_ferret(task, seed, p, None),
}


def measure(task, driver: str, seeds: range, success_probability: float | None) -> dict:
    """Run ``driver`` on ``task`` for every seed; the row of figures."""
    run = DRIVERS[driver]
    outcomes = [run(task, seed, success_probability) for seed in seeds]
    n = len(outcomes)
    row = {
        "task": task.name,
        "driver": driver,
        "p": success_probability or 1.0,
        "episodes": n,
        "success": sum(o.success for o in outcomes) / n,
    }
    for name in ("navigate", "open", "detect"):
        row[name] = sum(o.counts[name] for o in outcomes) / n
    row["actions"] = sum(o.actions for o in outcomes) / n
    return row


def main(argv=None) -> None:
    """Print the table for the tasks asked."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--task", action="append", help="a task name (default: all)")
    parser.add_argument(
        "--driver", action="append", choices=sorted(DRIVERS), help="default: all"
    )
    parser.add_argument(
        "--p", action="append", type=float, help="success probability (default: 1.0 and 0.9)"
    )
    args = parser.parse_args(argv)
    logging.disable(logging.WARNING)  # pyrobosim logs every action
    all_tasks = [tasks.test_world_task(), homes.home_task()]
    chosen = [t for t in all_tasks if not args.task or t.name in args.task]
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    print("task               driver         p    episodes success  nav   open  detect actions")
    for task in chosen:
        for p in [None if p == 1.0 else p for p in args.p or (1.0, 0.9)]:
            for driver in args.driver or DRIVERS:
                r = measure(task, driver, seeds, p)
                print(
                    f"{r['task']:<18} {r['driver']:<14} {r['p']:.1f}  {r['episodes']:>6}  "
                    f"{r['success']:7.3f} {r['navigate']:5.2f} {r['open']:5.2f} "
                    f"{r['detect']:6.2f} {r['actions']:6.2f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
