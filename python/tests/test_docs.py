"""The examples in the docstrings run, and say what they print."""

import doctest

import ferret


def test_package_docstring_example():
    result = doctest.testmod(ferret, verbose=False)
    assert result.attempted >= 7
    assert result.failed == 0


def test_engine_docstring_example():
    finder = doctest.DocTestFinder()
    tests = finder.find(ferret.Engine, "Engine", globs={})
    runner = doctest.DocTestRunner()
    for t in tests:
        runner.run(t)
    assert runner.tries >= 5
    assert runner.failures == 0
