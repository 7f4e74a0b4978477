"""Python values to the strings `--set` takes, shared by Pipeline.load, compare and sweep."""

from __future__ import annotations

from typing import Any, Iterable, Mapping


def ron_value(v: Any) -> str:
    """A Python value as RON text, as `--set key=VALUE` would be written."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "None"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(ron_value(x) for x in v) + ")"
    try:  # numpy scalars and arrays
        import numpy as np

        if isinstance(v, np.generic):
            return ron_value(v.item())
        if isinstance(v, np.ndarray):
            return ron_value(v.tolist())
    except ImportError:  # pragma: no cover
        pass
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a pipeline value")


def set_strings(sets: Mapping[str, Any] | Iterable[str] | None) -> list[str]:
    """`{"scene.spacing": 0.01}` (or `["scene.spacing=0.01"]`) as `--set` strings."""
    if sets is None:
        return []
    if isinstance(sets, Mapping):
        return [f"{k}={ron_value(v)}" for k, v in sets.items()]
    if isinstance(sets, str):
        return [sets]
    return list(sets)
