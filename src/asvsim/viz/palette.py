"""Colours of the pictures and videos (RGB, 0-255): one per semantic class, and the overlays.

The map uses a chart-like palette: blue water, sand-coloured land, grey quays, red-brown buildings.
The ego vessel is yellow, other vessels white with a dark outline, LiDAR returns red, the planner's
trajectory cyan, the trail white, waypoints magenta.
"""

from __future__ import annotations

from asvsim.world.scene import SemanticClass

RGB = tuple[int, int, int]

#: Background where there is no water (outside the water outline).
SHORE: RGB = (196, 186, 160)
WATER: RGB = (38, 92, 150)

CLASS_COLOURS: dict[SemanticClass, RGB] = {
    SemanticClass.UNKNOWN: (128, 128, 128),
    SemanticClass.WATER: WATER,
    SemanticClass.SKY: (170, 200, 230),
    SemanticClass.LAND: (186, 176, 146),
    SemanticClass.QUAY_WALL: (118, 118, 122),
    SemanticClass.BUILDING: (168, 92, 72),
    SemanticClass.BRIDGE: (92, 82, 72),
    SemanticClass.PIER: (110, 100, 90),
    SemanticClass.BUOY: (255, 120, 0),
    SemanticClass.VESSEL: (235, 235, 235),
    SemanticClass.VEGETATION: (74, 128, 62),
    SemanticClass.CRANE: (214, 168, 0),
    SemanticClass.LOCK: (100, 100, 124),
    SemanticClass.JETTY: (132, 112, 92),
}

EGO: RGB = (255, 214, 0)
OUTLINE: RGB = (20, 20, 20)
LIDAR: RGB = (255, 48, 48)
TRAIL: RGB = (255, 255, 255)
WAYPOINT: RGB = (240, 40, 220)
PLAN: RGB = (0, 230, 230)
VELOCITY: RGB = (60, 230, 60)
PANEL: RGB = (16, 20, 26)
TEXT: RGB = (230, 232, 236)
RADAR_ECHO: RGB = (120, 255, 120)


def class_colour(semantic: int) -> RGB:
    """The map colour of a semantic class (grey for an unknown value)."""
    try:
        return CLASS_COLOURS[SemanticClass(int(semantic))]
    except ValueError:
        return CLASS_COLOURS[SemanticClass.UNKNOWN]
