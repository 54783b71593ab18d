"""The bundled preset plans: JSON plan documents in a presets directory.

The directory is ``$ORBITWRIGHT_PRESETS_DIR`` when set, else ``shared/presets`` of the repository.
The files are written from :mod:`orbitwright.plan.sps2000` by ``make presets``; a preset's name
is its file name without ``.json``. Files are small, so every call reads them afresh (no cache).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from pydantic import BaseModel, ConfigDict

from orbitwright.plan.schema import Plan

PRESETS_DIR_ENV = "ORBITWRIGHT_PRESETS_DIR"
"""Environment variable naming the presets directory."""

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")


class PresetInfo(BaseModel):
    """What a preset list shows of one preset."""

    model_config = ConfigDict(frozen=True)

    name: str
    """File name without ``.json``: the key for :func:`load_preset`."""
    title: str
    """The plan's ``name``."""
    summary: str
    """First paragraph of the plan's ``description``."""
    steps: int
    """Number of steps in the plan."""


def presets_dir() -> Path:
    """The directory the presets are read from."""
    env = os.environ.get(PRESETS_DIR_ENV)
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[4] / "shared" / "presets"


def _path(name: str) -> Path | None:
    if not _NAME.match(name) or name.endswith(".json"):
        return None
    path = presets_dir() / f"{name}.json"
    return path if path.is_file() else None


def first_paragraph(text: str) -> str:
    """The text up to its first blank line, on one line."""
    para = re.split(r"\n\s*\n", text.strip(), maxsplit=1)[0]
    return " ".join(para.split())


def load_preset(name: str) -> Plan:
    """The preset plan ``name``.

    Raises
    ------
    KeyError
        If there is no preset of that name (names are file names, never paths).
    pydantic.ValidationError
        If the file is not a valid plan document.
    """
    path = _path(name)
    if path is None:
        raise KeyError(name)
    return Plan.model_validate_json(path.read_text(encoding="utf-8"))


def list_presets() -> list[PresetInfo]:
    """Every preset in the presets directory, by name (empty if the directory is missing)."""
    root = presets_dir()
    if not root.is_dir():
        return []
    out = []
    for path in sorted(root.glob("*.json")):
        if not _NAME.match(path.stem):
            continue
        plan = Plan.model_validate_json(path.read_text(encoding="utf-8"))
        out.append(PresetInfo(name=path.stem, title=plan.name,
                              summary=first_paragraph(plan.description), steps=len(plan.steps)))
    return out
