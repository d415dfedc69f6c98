"""Tasks that fail on purpose, for the distributed study's tests: pickled by value, so the
workers need not import this folder."""

import os

import gangway


def always_failing(bundle, method, machine, cell, expected):
    """Cell 3 of machine 0 fails at every attempt; the others are evaluated."""
    if (machine, cell) == (0, 3):
        raise RuntimeError("a worker lost its disk")
    return gangway.evaluate_cell(bundle, method, machine, cell, expected)


def failing_once(marker_folder):
    """A task whose cell 2 fails the first time it runs (the attempt leaves a marker)."""

    def task(bundle, method, machine, cell, expected):
        marker = os.path.join(marker_folder, f"{machine}-{cell}")
        if cell == 2 and not os.path.exists(marker):
            open(marker, "w").close()
            raise RuntimeError("the first attempt fails")
        return gangway.evaluate_cell(bundle, method, machine, cell, expected)

    return task
