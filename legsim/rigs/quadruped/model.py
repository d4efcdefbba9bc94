"""Where the quadruped's MJCF lives (``models/hydraulic_quadruped``)."""

from __future__ import annotations

from pathlib import Path

from legsim.resources import model_dir

QUAD_MODEL_DIR = model_dir("hydraulic_quadruped")
"""Folder of the quadruped's MJCF files."""


def scene_path() -> Path:
    """Path of ``models/hydraulic_quadruped/scene.xml`` (robot, floor, light, cameras)."""
    return QUAD_MODEL_DIR / "scene.xml"


def robot_path() -> Path:
    """Path of the generated robot file ``hydraulic_quadruped.xml``."""
    return QUAD_MODEL_DIR / "hydraulic_quadruped.xml"
