"""Where the MJCF models live, and the scene names."""

from __future__ import annotations

from pathlib import Path

from .errors import UnknownNameError

MODELS_DIR: Path = Path(__file__).resolve().parent / "models"
"""Directory holding ``justin.xml`` (the robot only) and the scene files."""

SCENES: dict[str, str] = {
    "scene": "scene.xml",  # window, table + mug, floor debris, sponge, wiper, broom
    "empty": "empty.xml",  # the robot on an empty floor
    "robot": "justin.xml",  # the robot alone (no floor): what Pinocchio loads
}
"""Scene name -> file name inside :data:`MODELS_DIR`."""


def robot_xml() -> Path:
    """Path of the robot model ``justin.xml``; its first top-level body is the robot (Pinocchio reads it)."""
    return MODELS_DIR / SCENES["robot"]


def scene_xml(name: str = "scene") -> Path:
    """Path of a scene file by scene name (see :data:`SCENES`), or an existing file path passed through."""
    if name in SCENES:
        return MODELS_DIR / SCENES[name]
    path = Path(name)
    if path.suffix == ".xml" and path.is_file():
        return path
    raise UnknownNameError(
        f"unknown scene {name!r}; valid scenes: {sorted(SCENES)} or a path to an .xml file"
    )
