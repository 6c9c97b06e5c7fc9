"""Where the project's files are, in a source checkout and in an installed wheel.

The repository keeps `conf/` and `domains/` at its top level; a wheel carries
them inside the package (see pyproject's force-include), so look there first.
"""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
DATA_DIR = PACKAGE_DIR / "data"


def _project_dir(name: str) -> Path:
    inside = PACKAGE_DIR / name
    return inside if inside.is_dir() else PACKAGE_DIR.parent / name


CONF_DIR = _project_dir("conf")
DOMAINS_DIR = _project_dir("domains")
