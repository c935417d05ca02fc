#!/usr/bin/env python3
"""Writes tex_bump_grey.png for tex_bump_map.pov: an 8-bit greyscale PNG
(POV-Ray rounds its bump heights to whole grey levels, unlike other files)
of slow ramps, where that rounding shows, and a raised disc (needs Pillow;
deterministic)."""
from PIL import Image
import os

here = os.path.dirname(os.path.abspath(__file__))
w, h = 24, 16
im = Image.new("L", (w, h))
for y in range(h):
    for x in range(w):
        g = 3 * x + y
        if (x - 15) ** 2 + (y - 8) ** 2 < 20:
            g += 90
        im.putpixel((x, y), g)
im.save(os.path.join(here, "tex_bump_grey.png"))
