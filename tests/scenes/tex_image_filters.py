#!/usr/bin/env python3
"""Writes the small test images of tex_image_filters.pov: tex_imgf.png
(6x4 RGBA), tex_imgf_rgb.png (the same without alpha) and
tex_imgf_grey.png (6x4 8-bit grey); needs Pillow; deterministic."""
from PIL import Image
import os

here = os.path.dirname(os.path.abspath(__file__))
w, h = 6, 4
rgba = Image.new("RGBA", (w, h))
grey = Image.new("L", (w, h))
for y in range(h):
    for x in range(w):
        k = (x * 7 + y * 13) % 11
        rgba.putpixel((x, y), ((x * 51) % 256, (k * 23) % 256, (255 - y * 60) % 256,
                               255 if (x + y) % 3 else 90))
        grey.putpixel((x, y), (k * 37 + 12) % 256)
rgba.save(os.path.join(here, "tex_imgf.png"))
rgba.convert("RGB").save(os.path.join(here, "tex_imgf_rgb.png"))
grey.save(os.path.join(here, "tex_imgf_grey.png"))
