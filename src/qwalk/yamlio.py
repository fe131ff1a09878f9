"""YAML round trips of config dataclasses (walk parameters, stabilizer configs) with errors that
name the file and the key.

A :class:`MappingFormat` reads a (nested) mapping into a frozen dataclass and writes one back:
a field whose type is itself a dataclass is a section, read from a nested mapping; every other
field is a value, passed to the dataclass, which validates it. Unknown keys are errors that name
the key by its dotted path and list the valid ones. Files are plain YAML mappings, written in
field order.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import yaml

from qwalk.errors import ParameterError

T = TypeVar("T")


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


class FieldError(ParameterError):
    """A field of a config dataclass is invalid: ``"{what} '{key}': {reason}"``, ``key`` its
    (dotted) name; :meth:`MappingFormat.from_mapping` prefixes the key with its section."""

    def __init__(self, what: str, key: str, reason: str) -> None:
        super().__init__(f"{what} '{key}': {reason}")
        self.what, self.key, self.reason = what, key, reason


def to_mapping(obj: Any) -> dict[str, Any]:
    """The dataclass ``obj`` as a mapping ``field -> value`` in field order, a section (a
    dataclass field) as a nested mapping."""
    return {
        f.name: to_mapping(value) if dataclasses.is_dataclass(value) else value
        for f in dataclasses.fields(obj)
        for value in (getattr(obj, f.name),)
    }


@functools.cache
def _sections(cls: type) -> dict[str, type]:
    """The fields of the dataclass ``cls`` whose type is a dataclass, and that type."""
    hints = typing.get_type_hints(cls)
    return {
        f.name: hints[f.name]
        for f in dataclasses.fields(cls)
        if dataclasses.is_dataclass(hints[f.name])
    }


@dataclass(frozen=True, kw_only=True)
class MappingFormat:
    """How a family of config dataclasses is read from and written to (nested) mappings and
    YAML files, and the words of its errors.

    The message templates are filled by :meth:`str.format`; ``{key}`` is the dotted key,
    ``{valid}`` the comma-separated valid names, ``{section}`` a dotted section name and
    ``{type}`` the name of the type found.

    Attributes:
        file: what a file holds, for the file errors ("walk parameter file").
        unknown_key: message of an unknown key (uses ``key``, ``valid``).
        not_mapping: message of a top level that is not a mapping (uses ``type``).
        section_not_mapping: message of a section that is not a mapping (uses ``section``,
            ``type``).
        not_section: message of a dotted key whose parent is a value (uses ``section``).
        file_in_errors: prefix an invalid key or value read from a file with ``"{path}: "``.
    """

    file: str
    unknown_key: str
    not_mapping: str
    section_not_mapping: str = ""
    not_section: str = ""
    file_in_errors: bool = False

    def from_mapping(self, cls: type[T], values: object, prefix: str = "") -> T:
        """The dataclass ``cls`` from a mapping; missing keys keep their defaults.

        Raises:
            ParameterError: ``values`` (or a section) is not a mapping, an unknown key, or what
                ``cls`` raises; a :class:`FieldError` gets its key prefixed with ``prefix``.
        """
        if not isinstance(values, dict):
            found = type(values).__name__
            raise ParameterError(
                self.section_not_mapping.format(section=prefix.rstrip("."), type=found)
                if prefix
                else self.not_mapping.format(type=found)
            )
        names = [f.name for f in dataclasses.fields(cls)]
        for key in values:
            if key not in names:
                raise ParameterError(
                    self.unknown_key.format(key=f"{prefix}{key}", valid=", ".join(names))
                )
        sections = _sections(cls)
        kwargs = {
            key: self.from_mapping(sections[key], value, f"{prefix}{key}.")
            if key in sections
            else value
            for key, value in values.items()
        }
        try:
            return cls(**kwargs)
        except FieldError as error:
            raise FieldError(error.what, f"{prefix}{error.key}", error.reason) from None

    def replace(self, obj: T, changes: Mapping[str, Any]) -> T:
        """A copy of the dataclass ``obj`` with dotted keys changed (``{"pid.pitch.p": 0.2}``).

        Raises:
            ParameterError: a parent that is not a section, an unknown key, or as
                :meth:`from_mapping`.
        """
        values = to_mapping(obj)
        for dotted, value in changes.items():
            node = values
            *parents, leaf = dotted.split(".")
            for depth, part in enumerate(parents):
                child = node.get(part) if isinstance(node, dict) else None
                if not isinstance(child, dict):
                    section = ".".join(parents[: depth + 1])
                    raise ParameterError(self.not_section.format(section=section))
                node = child
            if leaf not in node:
                raise ParameterError(self.unknown_key.format(key=dotted, valid=", ".join(node)))
            node[leaf] = value
        return self.from_mapping(type(obj), values)

    def read(self, cls: type[T], path: str | Path) -> T:
        """The dataclass ``cls`` from a YAML file (an empty file gives the defaults).

        Raises:
            ParameterError: the file is missing or not valid YAML (the message names the file),
                or a key or value is invalid (see :meth:`from_mapping`).
        """
        values = read_mapping(path, self.file)
        if not self.file_in_errors:
            return self.from_mapping(cls, values)
        try:
            return self.from_mapping(cls, values)
        except ParameterError as error:
            raise ParameterError(f"{path}: {error}") from None

    def write(self, obj: Any, path: str | Path) -> Path:
        """Write the dataclass ``obj`` as (nested) YAML in field order; returns the path."""
        return write_mapping(path, to_mapping(obj))
