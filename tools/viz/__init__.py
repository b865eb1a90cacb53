"""Shared code of the viewers and recorders (tools/spy, log, replay, watch,
render): the map geometry, the palette, the LCM log reader and the drawing
of a frame. Import `viz.boot` first: it moves the process into the venv."""
