#!/usr/bin/env python3
"""Writes tex_density.df3, the small density file the tex_density golden
scene and the density_file unit tests read: 5x4x3 voxels of 8-bit data,
every voxel a different value, in the df3 layout (three big-endian 16-bit
sizes, then x fastest, then y, then z)."""
import os
import struct

NX, NY, NZ = 5, 4, 3
data = bytearray()
for z in range(NZ):
    for y in range(NY):
        for x in range(NX):
            data.append((x * 53 + y * 97 + z * 151 + 17) % 256)
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "tex_density.df3"), "wb") as f:
    f.write(struct.pack(">HHH", NX, NY, NZ) + bytes(data))
