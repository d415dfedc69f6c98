"""`Parameters` and `Machine`: a checked parameter set, and states solved into actuator forces."""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Optional, Union

from . import _native
from ._tables import arrays, as_table, states_columns
from ._toml_text import toml_text

PathLike = Union[str, os.PathLike]


class Parameters:
    """A machine's parameters (docs/model.md's names, SI units), checked as the command line
    checks a parameter file: the same rules and the same messages (`ParameterError`).

    `Parameters()` is the default machine; `Parameters({"h0": 1.8})` the defaults with those
    values; `Parameters.load("machine.toml")` a parameter file.
    """

    __slots__ = ("_native",)

    def __init__(self, values: Optional[Mapping[str, Any]] = None) -> None:
        if values is None:
            self._native = _native.Parameters()
        elif isinstance(values, Mapping):
            self._native = _native.Parameters.from_toml(toml_text(values, _native.ParameterError, "parameters (dict)"), "parameters (dict)")
        else:
            raise TypeError(f"Parameters takes a dict of parameter values (or nothing, for the defaults), not {type(values).__name__}; Parameters.load(path) reads a file")

    @classmethod
    def load(cls, path: PathLike) -> "Parameters":
        """The parameter file at `path` (TOML): the defaults with the file's values."""
        parameters = cls.__new__(cls)
        parameters._native = _native.Parameters.load(os.fspath(path))
        return parameters

    @classmethod
    def _of(cls, native: "_native.Parameters") -> "Parameters":
        parameters = cls.__new__(cls)
        parameters._native = native
        return parameters

    def to_dict(self) -> dict:
        """Every parameter by name (what `gangway params` prints)."""
        return json.loads(self._native.to_json())

    @property
    def platform_kind(self) -> str:
        """`3upu-up` (the three-legged platform) or `6ups` (the hexapod)."""
        return self._native.platform_kind

    def __getitem__(self, name: str) -> Any:
        values = self.to_dict()
        if name not in values:
            raise KeyError(f"no parameter `{name}`")
        return values[name]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Parameters) and self._native == other._native

    def __repr__(self) -> str:
        return f"Parameters(platform_kind={self.platform_kind!r})"


class Machine:
    """The whole machine of a parameter set: states solved into every actuator force.

    `Machine()` is the default machine; `Machine(Parameters.load("machine.toml"))` another.
    A `Machine` may be used from several threads at once.
    """

    __slots__ = ("_native", "_parameters")

    def __init__(self, parameters: Optional[Parameters] = None) -> None:
        if parameters is None:
            parameters = Parameters()
        if not isinstance(parameters, Parameters):
            raise TypeError(f"Machine takes Parameters, not {type(parameters).__name__}: Machine(Parameters({{...}})) or Machine(Parameters.load(path))")
        self._parameters = parameters
        self._native = _native.Machine(parameters._native)

    @property
    def parameters(self) -> Parameters:
        """The machine's parameters."""
        return self._parameters

    @property
    def input_columns(self) -> list:
        """Every column a states table may have on this machine (docs/model.md)."""
        return self._native.input_columns

    @property
    def output_columns(self) -> list:
        """The columns `solve` returns, in order."""
        return self._native.output_columns

    def solve(self, states: Any, load: str = "full", platform: Optional[str] = None, as_frame: Optional[bool] = None) -> Any:
        """Solves every row of `states` into the actuator forces.

        `states` maps column names (docs/model.md's input columns, as `gangway solve` takes
        them: `gamma alpha l5` required, the ship's `surge … yaw` with `_d _dd`, the platform's
        `h a b` …) to one-dimensional arrays of one value per row, or is a pandas DataFrame.
        `load` is the load model (`full`, `equivalent-cog`, `static`); `platform="hold"` holds
        the hexapod's top still in the world. Returns the output columns (`t T1 T2 F4 F5 F_pp`,
        the legs' forces and lengths, the load): a DataFrame when pandas is installed (or
        `as_frame=True`), otherwise a dict of numpy arrays. A row that cannot be solved raises
        `StatesError` with its row (from 1) and reason; nothing is returned.

        The GIL is released while the rows are solved.
        """
        names, buffers = states_columns(states)
        solved = self._native.solve_columns(names, buffers, load, platform)
        return as_table(arrays(self.output_columns, solved), as_frame)

    def solve_file(self, states: PathLike, out: PathLike, load: str = "full", platform: Optional[str] = None, threads: Optional[int] = None) -> int:
        """Solves the states file `states` (CSV) into `out` exactly as `gangway solve` does: the
        same checks and messages, the output written whole or not at all, on `threads` threads
        (all cores when None; the same bytes for any number). Returns the rows."""
        return self._native.solve_file(os.fspath(states), os.fspath(out), load, platform, threads)

    def __repr__(self) -> str:
        return f"Machine(platform_kind={self.parameters.platform_kind!r})"
