"""A dict of a parameter set or a scenario as the TOML text its file would hold, so that it goes
through the file's own checks and gets the file's messages."""

from __future__ import annotations

import json
import math
from typing import Any, Mapping

import numpy as np

from . import _native

#: Non-finite numbers travel to the compiled module as these strings (JSON has no infinity), and
#: are written as TOML's `inf`, `-inf` and `nan`, which the checks then refuse with their key.
_NON_FINITE = {math.inf: "\u0000inf", -math.inf: "\u0000-inf"}
_NAN = "\u0000nan"


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return _NAN if math.isnan(value) else _NON_FINITE[value]
    return value


def toml_text(values: Mapping[str, Any], error: type, label: str) -> str:
    """`values` as TOML text; what TOML cannot hold (None, an object) raises `error`."""
    try:
        text = json.dumps(_plain(values))
    except TypeError as problem:
        raise error(f"{label}: {problem}") from None
    try:
        return _native.json_to_toml(text)
    except _native.GangwayError as problem:
        raise error(f"{label}: {problem}") from None
