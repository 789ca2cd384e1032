#!/usr/bin/env python3
"""nrrd_files.py OUTDIR: NRRD files written by pynrrd for nrrd_reader_test.

Every scalar type in raw (both byte orders), gzip (both) and ascii encodings,
attached; detached headers with raw, gzip and text data files; placement by
space directions + space origin, by spacings alone, by spacings with axis mins
and cell centering, and by nothing; line skip / byte skip (also -1) built
around pynrrd's own output and checked by reading it back with pynrrd. See
common.py for the manifest."""
import gzip
import os
import sys

from common import TYPES, flat_list, positions, require, samples, write_manifest

np, nrrd = require(["numpy", "nrrd"], "nrrd_files.py")

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
entries = []
SHAPE = (4, 3, 2)


def add(name, data, origin, steps, note, read_back=True, **fields):
    if read_back:  # pynrrd reads the file back identically
        back, _ = nrrd.read(os.path.join(out, name))
        assert np.array_equal(back, data, equal_nan=True), name
    entries.append(dict(path=name, dims=list(data.shape), values=flat_list(data), type=str(data.dtype.name),
                        positions=positions(origin, steps, data.shape), note=note, **fields))


UNIT = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
for t in TYPES:
    for encoding, orders in (("raw", "<>"), ("gzip", "<>"), ("ascii", "=")):
        # pynrrd prints 64-bit integers in ascii as %.17g: exact within 2^53 only.
        base = samples(t, SHAPE, magnitude=2**53 if encoding == "ascii" else None)
        for order in orders:
            data = base.astype(np.dtype(t).newbyteorder(order)) if order != "=" else base
            name = f"{t}_{encoding}_{'big' if order == '>' else 'little'}.nrrd"
            nrrd.write(os.path.join(out, name), data, {"encoding": encoding})
            add(name, data, [0, 0, 0], UNIT, f"{t} {encoding}")

# Placement. Oblique, non-orthogonal directions with an origin (LPS space).
data = samples("int16", (5, 4, 3), seed=7)
dirs = [[0.5, 0.25, 0.0], [-0.1, 0.75, 0.2], [0.0, -0.3, -1.25]]
origin = [10.5, -3.0, 7.25]
nrrd.write(os.path.join(out, "directions.nrrd"), data,
           {"encoding": "raw", "space": "left-posterior-superior", "space directions": dirs, "space origin": origin})
add("directions.nrrd", data, origin, dirs, "space directions + origin")
# Spacings alone (one negative): sample 0 at the origin.
spacings = [0.5, -2.0, 3.0]
nrrd.write(os.path.join(out, "spacings.nrrd"), data, {"encoding": "gzip", "spacings": spacings})
add("spacings.nrrd", data, [0, 0, 0], np.diag(spacings), "spacings")
# Spacings with axis mins: node-centred samples start at the min, cell-centred half a spacing in.
mins = [-1.0, 2.0, 0.5]
nrrd.write(os.path.join(out, "axis_mins.nrrd"), data,
           {"encoding": "raw", "spacings": spacings, "axis mins": mins, "centerings": ["cell", "node", "cell"]})
add("axis_mins.nrrd", data, [mins[0] + 0.25, mins[1], mins[2] + 1.5], np.diag(spacings), "axis mins, centers")

# Detached headers: pynrrd writes NAME.nhdr and its data file beside it.
for encoding in ("raw", "gzip", "ascii"):
    data = samples("float32", (3, 4, 5), seed=3).astype(">f4" if encoding != "ascii" else "f4")
    name = f"detached_{encoding}.nhdr"
    nrrd.write(os.path.join(out, name), data, {"encoding": encoding, "spacings": [1.5, 1.5, 0.5]},
               detached_header=True)
    add(name, data, [0, 0, 0], np.diag([1.5, 1.5, 0.5]), f"detached {encoding}")


def detached_with_skips(name, data, encoding, line_skip, byte_skip, body, read_back=True):
    """A detached header (pynrrd's) whose data file is body(pynrrd's data bytes)."""
    nrrd.write(os.path.join(out, name + ".nhdr"), data, {"encoding": encoding}, detached_header=True)
    header = open(os.path.join(out, name + ".nhdr")).read()
    data_file = [l.split(": ", 1)[1] for l in header.splitlines() if l.startswith("data file: ")][0]
    raw = open(os.path.join(out, data_file), "rb").read()
    with open(os.path.join(out, data_file), "wb") as f:
        f.write(body(raw))
    header = header.rstrip("\n") + f"\nline skip: {line_skip}\nbyte skip: {byte_skip}\n"
    with open(os.path.join(out, name + ".nhdr"), "w") as f:
        f.write(header)
    add(name + ".nhdr", data, [0, 0, 0], UNIT, f"line skip {line_skip}, byte skip {byte_skip}, {encoding}",
        read_back, line_skip=line_skip, byte_skip=byte_skip)


data = samples("uint16", (4, 4, 3), seed=5).astype("<u2")
junk_lines = b"a junk line\nanother one\n\n"
# raw: three lines, then 7 bytes, then the data.
detached_with_skips("skip_raw", data, "raw", 3, 7, lambda raw: junk_lines + b"\x00junk!\x01" + raw)
# raw, byte skip -1: the data are the file's last bytes (and the lines are skipped first).
detached_with_skips("skip_raw_end", data, "raw", 1, -1, lambda raw: b"header of another format\n" + b"\xff" * 33 + raw)
# gzip: lines skipped in the file, bytes skipped in the decompressed stream,
# as Teem defines it. (pynrrd 1.1.3 skips the bytes twice, before and after
# decompressing, so it cannot check this file.)
detached_with_skips("skip_gzip", data, "gzip", 2, 5,
                    lambda raw: b"one\ntwo\n" + gzip.compress(b"\x01\x02\x03\x04\x05" + gzip.decompress(raw)),
                    read_back=False)
detached_with_skips("skip_ascii", data, "ascii", 3, 4, lambda raw: junk_lines + b"xyz " + raw)

write_manifest(out, entries, pynrrd=nrrd.__version__)
