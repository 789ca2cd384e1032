"""Reader for the EXR files exr_write.py writes (scanline, NO_COMPRESSION, FLOAT).

For the tools' own tests and scripts; anything else (other compressions,
tiles, half pixels) is refused with ValueError. vkvr's C++ reader
(renderer/image/) reads every EXR.
"""

import struct

import numpy as np


def read_exr(path):
    """(rgba H x W x 4 float32, {string attribute: value})."""
    data = open(path, "rb").read()
    if len(data) < 8 or struct.unpack_from("<i", data, 0)[0] != 20000630:
        raise ValueError("%s: not an OpenEXR file" % path)
    if data[4] != 2 or any(data[5:8]):
        raise ValueError("%s: only single-part scanline files are read here" % path)
    pos, attrs, strings = 8, {}, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        tend = data.index(b"\0", end + 1)
        type_name = data[end + 1:tend].decode()
        size = struct.unpack_from("<i", data, tend + 1)[0]
        value = data[tend + 5:tend + 5 + size]
        attrs[name] = (type_name, value)
        if type_name == "string":
            strings[name] = value.decode("utf-8")
        pos = tend + 5 + size
    pos += 1
    if attrs["compression"][1] != b"\0":
        raise ValueError("%s: compressed EXR not read here" % path)
    xmin, ymin, xmax, ymax = struct.unpack("<iiii", attrs["dataWindow"][1])
    width, height = xmax - xmin + 1, ymax - ymin + 1
    chlist, channels, k = attrs["channels"][1], [], 0
    while chlist[k] != 0:
        end = chlist.index(b"\0", k)
        if struct.unpack_from("<i", chlist, end + 1)[0] != 2:
            raise ValueError("%s: only FLOAT channels are read here" % path)
        channels.append(chlist[k:end].decode())
        k = end + 17
    offsets = struct.unpack_from("<%dQ" % height, data, pos)
    planes = {}
    rgba = np.zeros((height, width, 4), np.float32)
    for off in offsets:
        y, size = struct.unpack_from("<ii", data, off)
        line = np.frombuffer(data, "<f4", width * len(channels), off + 8).reshape(len(channels), width)
        for c, name in enumerate(channels):
            planes.setdefault(name, np.zeros((height, width), np.float32))[y - ymin] = line[c]
    for c, name in enumerate("RGBA"):
        if name in planes:
            rgba[:, :, c] = planes[name]
    return rgba, strings
