"""Shared fixtures: the domains of ferret-core's doc examples."""

import pytest

import ferret

# ferret-core's `Engine` doc example, with its query declared by name
# (the Python engine takes a query's name).
MARKED = """
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
query marked = find(object(?x)):(<marked(?x)>).
"""

# ferret-core's crate-level example: the paper's Example 2.
EXAMPLE2 = """
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
prior observed-mark(?x, ?l) : 0.5;
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
query marked = find(object(?x)):(<marked(?x)>).
"""


@pytest.fixture
def marked():
    return ferret.Domain.parse(MARKED)


@pytest.fixture
def example2():
    return ferret.Domain.parse(EXAMPLE2)
