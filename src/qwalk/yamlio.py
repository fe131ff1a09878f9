"""Reading the YAML files of users (parameters, stabilizer configs) with errors that name them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from qwalk.errors import ParameterError


def read_mapping(path: str | Path, what: str) -> dict[str, Any]:
    """The mapping in a YAML file (an empty file gives ``{}``).

    Args:
        path: the file.
        what: what the file holds, for the messages ("walk parameter file").

    Raises:
        ParameterError: the file is missing or unreadable, not valid YAML, or not a mapping; the
            message names the file.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ParameterError(f"{what} not found: {path}") from None
    except OSError as error:
        raise ParameterError(f"cannot read {what} {path}: {error}") from None
    try:
        values = yaml.safe_load(text)
    except yaml.YAMLError as error:
        first_line = str(error).splitlines()[0]
        raise ParameterError(f"{path} is not valid YAML: {first_line}") from None
    if values is None:
        return {}
    if not isinstance(values, dict):
        raise ParameterError(f"{path} must be a mapping, got a {type(values).__name__}")
    return values


def write_mapping(path: str | Path, values: dict[str, Any]) -> Path:
    """Write a mapping as YAML in its own order; returns the path."""
    path = Path(path)
    path.write_text(yaml.safe_dump(values, sort_keys=False), encoding="utf-8")
    return path
