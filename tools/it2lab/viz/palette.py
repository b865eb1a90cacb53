"""Colours shared by watch and render, so the tests can look for them in a
screenshot. Each element has a colour no other one uses."""

BACKGROUND = "#ffffff"
BORDER = "#202020"        # the world's edge (the walls' inner faces)
OBSTACLE = "#5a5a66"
START = "#9467bd"
GOAL = "#2ca02c"
ROBOT = "#1f4fd8"
HEADING = "#ffffff"
BEAM_HIT = "#ff7f0e"
BEAM_FREE = "#f3d9c0"
PATH = "#1f77b4"          # the current episode
TRAIL = "#b8b8b8"         # earlier episodes
EVAL = "#d62728"          # the greedy evaluation episode
TEXT = "#111111"


def rgb(hex_colour):
    """'#rrggbb' as an (r, g, b) tuple of 0..255."""
    h = hex_colour.lstrip("#")
    return tuple(int(h[i:i + 2], 16) for i in (0, 2, 4))
