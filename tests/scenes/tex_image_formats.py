#!/usr/bin/env python3
"""Writes the test image of tex_image_formats.pov in every format strahl
reads: tex_img.{png,jpg,gif,tga,ppm,pgm} (needs Pillow; deterministic)."""
from PIL import Image, ImageDraw
import os

here = os.path.dirname(os.path.abspath(__file__))
w, h = 32, 24
im = Image.new("RGB", (w, h))
d = ImageDraw.Draw(im)
for y in range(h):
    for x in range(w):
        im.putpixel((x, y), (x * 8, y * 10, 255 - x * 4 - y * 4))
d.rectangle([4, 4, 12, 12], fill=(255, 255, 0))
d.ellipse([16, 6, 28, 18], fill=(200, 30, 60))
d.line([0, 23, 31, 0], fill=(255, 255, 255), width=2)
im.save(os.path.join(here, "tex_img.png"))
im.save(os.path.join(here, "tex_img.jpg"), quality=90)
im.save(os.path.join(here, "tex_img.tga"))
im.save(os.path.join(here, "tex_img.ppm"))
im.convert("L").save(os.path.join(here, "tex_img.pgm"))
pal = im.quantize(colors=16, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
pal.save(os.path.join(here, "tex_img.gif"), transparency=0, interlace=False)
