"""Columns between numpy (or pandas) and the compiled module: native f64 bytes, one copy each way."""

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


def column_bytes(name: str, values: Any) -> bytes:
    """`values` as native f64 bytes; a column is one-dimensional."""
    array = np.ascontiguousarray(values, dtype=np.float64)
    if array.ndim != 1:
        raise StatesError(f"states: column `{name}` has shape {array.shape}: a column is one-dimensional (one value per row)")
    return array.tobytes()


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
        return pandas.read_csv(path, keep_default_na=False, na_values={c: [""] for c in _utilisations(path)})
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


def states_columns(states: Union[Mapping[str, Any], Any]) -> tuple:
    """The names and bytes of a states table: a mapping of column name to 1-D values, or a
    DataFrame."""
    items = states.items() if hasattr(states, "items") else None
    if items is None:
        raise StatesError("states: give a mapping of column name to values, or a pandas DataFrame")
    names, buffers = [], []
    for name, values in items:
        names.append(str(name))
        buffers.append(column_bytes(str(name), values))
    return names, buffers
