"""Minimal OpenEXR writer: one part, scanline, NO_COMPRESSION, RGBA FLOAT.

Debian 12 has no Python binding for OpenEXR, so the VTK tools write the file
themselves, following "The OpenEXR File Layout" (openexr.com): magic number,
version field, header (attributes, then a null byte), line offset table,
then one scanline block per line. Every number is little-endian. Channels
are stored in alphabetical order (A, B, G, R), as the format requires.
String attributes (type "string": the bytes, no terminator) carry the spec
and the renderer settings, like every image vkvr writes.
"""

import os
import struct
import tempfile

import numpy as np

_MAGIC = 20000630
_VERSION = 2  # single-part scanline file, no flags
_FLOAT = 2    # pixel type FLOAT (32-bit)


def _attribute(name, type_name, value):
    return name.encode() + b"\0" + type_name.encode() + b"\0" + struct.pack("<i", len(value)) + value


def _channel_list(names):
    out = b""
    for name in names:
        # name, pixel type, pLinear, 3 reserved bytes, xSampling, ySampling
        out += name.encode() + b"\0" + struct.pack("<iB3xii", _FLOAT, 0, 1, 1)
    return out + b"\0"


def encode_exr(rgba, attributes=None):
    """Bytes of an EXR file holding rgba (H x W x 4, row 0 = top of the picture)."""
    rgba = np.asarray(rgba, dtype="<f4")
    if rgba.ndim != 3 or rgba.shape[2] != 4 or rgba.shape[0] < 1 or rgba.shape[1] < 1:
        raise ValueError("encode_exr: expected an H x W x 4 array, got shape %s" % (rgba.shape,))
    height, width = rgba.shape[0], rgba.shape[1]
    channels = ["A", "B", "G", "R"]
    plane = {"R": 0, "G": 1, "B": 2, "A": 3}

    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = b"".join([
        _attribute("channels", "chlist", _channel_list(channels)),
        _attribute("compression", "compression", b"\0"),
        _attribute("dataWindow", "box2i", box),
        _attribute("displayWindow", "box2i", box),
        _attribute("lineOrder", "lineOrder", b"\0"),  # INCREASING_Y
        _attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0)),
        _attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0)),
        _attribute("screenWindowWidth", "float", struct.pack("<f", 1.0)),
    ])
    for name, text in sorted((attributes or {}).items()):
        header += _attribute(name, "string", text.encode("utf-8"))
    header += b"\0"

    prefix = struct.pack("<ii", _MAGIC, _VERSION) + header
    line_bytes = width * len(channels) * 4
    block_size = 8 + line_bytes  # y, data size, pixels
    table_end = len(prefix) + 8 * height
    offsets = struct.pack("<%dQ" % height, *(table_end + y * block_size for y in range(height)))

    # Per line: all A of the line, then all B, G, R.
    planar = np.stack([rgba[:, :, plane[c]] for c in channels], axis=1)  # H x 4 x W
    blocks = bytearray()
    for y in range(height):
        blocks += struct.pack("<ii", y, line_bytes)
        blocks += planar[y].tobytes()
    return prefix + offsets + bytes(blocks)


def write_exr(path, rgba, attributes=None):
    """Writes atomically: a temporary file in the same folder, then a rename."""
    data = encode_exr(rgba, attributes)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".exr", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
