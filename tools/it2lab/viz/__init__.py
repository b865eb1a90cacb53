"""The viewers (it2 watch, it2 render) and what they share: the map
geometry seen from the viewers (world), the palette, the LCM log reader
(runlog), the drawing of a frame (draw), and it2-record (record.c), the
recorder `it2 log` runs."""
