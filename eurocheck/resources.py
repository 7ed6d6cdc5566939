"""Where the shipped rule files and report templates are, installed or in a source checkout."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def data_dir(name: str) -> Path:
    """The folder `name` ("rules" or "templates"): inside the installed package, else the repository top level."""
    packaged = Path(str(resources.files("eurocheck"))) / "_data" / name
    if packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parent.parent / name
    if checkout.is_dir():
        return checkout
    raise FileNotFoundError(f"eurocheck data folder {name!r} is missing from the installation ({packaged})")


def shipped_rule_files() -> list[Path]:
    return sorted(data_dir("rules").glob("*.toml"))
