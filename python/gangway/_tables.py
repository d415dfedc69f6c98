"""Columns between numpy (or pandas) and the compiled module: native f64 bytes (a copy or two in,
one out), no Python work per row."""

from __future__ import annotations

import csv
import os
from typing import Any, Dict, Mapping, Optional, Union

import numpy as np

from ._native import StatesError, read_numeric_csv

Columns = Dict[str, np.ndarray]


def pandas_or_none() -> Any:
    """The pandas module, or None when it is not installed."""
    try:
        import pandas
    except ImportError:
        return None
    return pandas


def column_bytes(name: str, values: Any, error: type = StatesError, label: str = "states") -> bytes:
    """`values` as native f64 bytes: one-dimensional, of real numbers (integers or floats; not
    booleans, dates, text or complex numbers, which would be read as something they are not)."""
    try:
        array = np.asarray(values)
    except (TypeError, ValueError) as problem:
        raise error(f"{label}: column `{name}`: {problem}") from None
    if array.ndim != 1:
        raise error(f"{label}: column `{name}` has shape {array.shape}: a column is one-dimensional (one value per row)")
    if array.dtype.kind not in "fiu":
        raise error(f"{label}: column `{name}` holds {array.dtype} values: a column holds real numbers (SI units, docs/model.md)")
    return np.ascontiguousarray(array, dtype=np.float64).tobytes()


def arrays(names: list, buffers: list) -> Columns:
    """The compiled module's columns as writable numpy arrays (no copy)."""
    return {name: np.frombuffer(buffer, dtype=np.float64) for name, buffer in zip(names, buffers)}


def as_table(columns: Columns, as_frame: Optional[bool]) -> Any:
    """`columns` as a DataFrame when `as_frame` is True, or None and pandas is installed;
    otherwise as the mapping of name to array."""
    pandas = pandas_or_none() if as_frame is not False else None
    if as_frame and pandas is None:
        raise ImportError("as_frame=True needs pandas: pip install pandas")
    if pandas is None:
        return columns
    return pandas.DataFrame(columns, copy=False)


def read_numbers(path: Union[str, os.PathLike], as_frame: Optional[bool]) -> Any:
    """A numeric CSV file the crate wrote (a time series, a solve's output), its values to the bit."""
    names, buffers = read_numeric_csv(os.fspath(path))
    return as_table(arrays(names, buffers), as_frame)


def read_cells(path: Union[str, os.PathLike], as_frame: Optional[bool]) -> Any:
    """`operability.csv`: numbers as floats, `operable` as booleans, `binding` as text."""
    pandas = pandas_or_none() if as_frame is not False else None
    if pandas is not None:
        # pandas before 3 parses floats exactly only when asked to.
        exact = {"float_precision": "round_trip"} if int(pandas.__version__.split(".")[0]) < 3 else {}
        return pandas.read_csv(path, keep_default_na=False, na_values={c: [""] for c in _utilisations(path)}, **exact)
    with open(path, newline="") as file:
        rows = list(csv.DictReader(file))
    names = list(rows[0].keys()) if rows else _header(path)
    table: Dict[str, Any] = {}
    for name in names:
        values = [row[name] for row in rows]
        if name == "operable":
            table[name] = np.array([v == "true" for v in values], dtype=bool)
        elif name == "binding":
            table[name] = values
        else:
            table[name] = np.array([float(v) if v != "" else np.nan for v in values], dtype=np.float64)
    return table


def _header(path: Union[str, os.PathLike]) -> list:
    with open(path, newline="") as file:
        return next(csv.reader(file))


def _utilisations(path: Union[str, os.PathLike]) -> list:
    return [name for name in _header(path) if name.startswith("utilisation_")]


def states_columns(states: Union[Mapping[str, Any], Any], error: type = StatesError, label: str = "states") -> tuple:
    """The names and bytes of a table: a mapping of column name to 1-D values, or a DataFrame."""
    if not hasattr(states, "items"):
        raise error(f"{label}: give a mapping of column name to values, or a pandas DataFrame (found {type(states).__name__})")
    names, buffers = [], []
    for name, values in states.items():
        names.append(str(name))
        buffers.append(column_bytes(str(name), values, error, label))
    return names, buffers
