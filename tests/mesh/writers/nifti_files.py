#!/usr/bin/env python3
"""nifti_files.py OUTDIR [REAL.nii.gz]: NIfTI files written by nibabel for
nifti_reader_test.

Every scalar datatype in .nii and .nii.gz, both byte orders; placement by an
sform, by a qform (a rotation with qfac -1), by both (the sform wins) and by
neither (pixdim scaling, origin 0: the standard's method 1, which is not
nibabel's centred fallback); scl_slope/scl_inter; 4-D with one volume; and
files vkvr refuses (4-D with several volumes, 5-D, 2-D, complex, NIfTI-2, a
.hdr/.img pair), each with the words its message must hold. Positions come
from nibabel's own affine where it reads the file's s- or q-form. With
REAL.nii.gz, nibabel's reading of it goes to OUTDIR/real.json and real.f64
(the samples, float64, i fastest)."""
import os
import struct
import sys

from common import TYPES, flat_list, positions, require, samples, write_manifest

np, nib = require(["numpy", "nibabel"], "nifti_files.py")

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
entries = []
SHAPE = (4, 3, 2)
OBLIQUE = np.array([[0.0, -2.0, 0.25, 90.0], [1.5, 0.0, 0.0, -126.0], [0.1, 0.0, 3.0, -72.5], [0, 0, 0, 1]])


def image(data, affine=OBLIQUE, endian="<"):
    header = nib.Nifti1Header(endianness=endian)
    img = nib.Nifti1Image(data, None, header=header, dtype=data.dtype)
    img.set_sform(affine, code=2)
    img.set_qform(None, code=0)
    return img


def affine_positions(path, shape):
    """Sample positions from nibabel's affine of the file as written."""
    a = nib.load(os.path.join(out, path)).affine
    return positions(a[:3, 3], a[:3, :3].T, shape)


def add(path, data, pos, note, **fields):
    loaded = np.asanyarray(nib.load(os.path.join(out, path)).dataobj)  # nibabel reads back what it wrote
    assert loaded.dtype.name == data.dtype.name and np.array_equal(loaded.reshape(data.shape), data), path
    entries.append(dict(path=path, dims=list(data.shape[:3]), values=flat_list(data.reshape(data.shape[:3], order="F")),
                        type=data.dtype.name, positions=pos, note=note, **fields))


for t in TYPES:
    for endian in "<>":
        for ext in (".nii", ".nii.gz"):
            data = samples(t, SHAPE, seed=TYPES.index(t)).astype(np.dtype(t).newbyteorder(endian))
            name = f"{t}_{'big' if endian == '>' else 'little'}{ext}"
            nib.save(image(data, endian=endian), os.path.join(out, name))
            add(name, data, affine_positions(name, SHAPE), f"{t} {ext}")

data = samples("int16", (5, 4, 3), seed=11)
# qform only: a rotation and a reflection (qfac -1), zooms (1.5, 2, 0.5), an offset.
c, s = np.cos(0.4), np.sin(0.4)
rigid = np.array([[c, -s, 0, 12.0], [s, c, 0, -7.5], [0, 0, -1, 30.0], [0, 0, 0, 1]]) @ np.diag([1.5, 2.0, 0.5, 1])
img = image(data)
img.set_sform(None, code=0)
img.set_qform(rigid, code=1)
nib.save(img, os.path.join(out, "qform.nii"))
assert nib.load(os.path.join(out, "qform.nii")).header["pixdim"][0] == -1
add("qform.nii", data, affine_positions("qform.nii", data.shape), "qform, qfac -1")
# Both: the sform is used.
img = image(data)
img.set_qform(rigid, code=1)
nib.save(img, os.path.join(out, "both.nii.gz"))
add("both.nii.gz", data, affine_positions("both.nii.gz", data.shape), "sform and qform")
# Neither: pixdim scaling from the origin.
img = nib.Nifti1Image(data, None)
img.header.set_zooms((2.0, 3.0, 0.5))
nib.save(img, os.path.join(out, "pixdim.nii"))
hdr = nib.load(os.path.join(out, "pixdim.nii")).header
assert hdr["sform_code"] == 0 and hdr["qform_code"] == 0
add("pixdim.nii", data, positions([0, 0, 0], np.diag(hdr.get_zooms()), data.shape), "pixdim scaling")

# scl_slope / scl_inter, set in the header bytes nibabel wrote; nibabel's scaled values expected.
nib.save(image(data), os.path.join(out, "scaled.nii"))
with open(os.path.join(out, "scaled.nii"), "r+b") as f:
    f.seek(112)
    f.write(struct.pack("<ff", 0.5, -3.0))
scaled = nib.load(os.path.join(out, "scaled.nii"))
assert scaled.dataobj.slope == 0.5 and scaled.dataobj.inter == -3.0
values = np.asarray(scaled.dataobj.get_unscaled(), dtype=np.float64) * np.float64(0.5) - np.float64(3.0)
assert np.array_equal(values, scaled.get_fdata())
entries.append(dict(path="scaled.nii", dims=list(data.shape), values=flat_list(values), type="int16",
                    positions=affine_positions("scaled.nii", data.shape), note="scl_slope 0.5, scl_inter -3"))

# 4-D with one volume: read as 3-D.
four = samples("float32", (4, 3, 2, 1), seed=2)
nib.save(image(four), os.path.join(out, "one_volume_4d.nii"))
add("one_volume_4d.nii", four, affine_positions("one_volume_4d.nii", SHAPE), "4-D, one volume")

refused = []
nib.save(image(samples("float32", (4, 3, 2, 3))), os.path.join(out, "three_volumes.nii.gz"))
refused.append(dict(path="three_volumes.nii.gz", where="byte 48", words=["dim[4]", "3 time points"]))
nib.save(image(samples("uint8", (4, 3, 2, 1, 2))), os.path.join(out, "five_d.nii"))
refused.append(dict(path="five_d.nii", where="byte 50", words=["dim[5]"]))
nib.save(image(samples("uint8", (4, 3))), os.path.join(out, "two_d.nii"))
refused.append(dict(path="two_d.nii", where="byte 40", words=["dim[0]", "2-D"]))
nib.save(image(np.ones(SHAPE, np.complex64)), os.path.join(out, "complex.nii"))
refused.append(dict(path="complex.nii", where="byte 70", words=["COMPLEX64"]))
nib.save(nib.Nifti2Image(samples("int16", SHAPE), OBLIQUE), os.path.join(out, "nifti2.nii"))
refused.append(dict(path="nifti2.nii", where="byte 0", words=["NIfTI-2"]))
nib.save(nib.Nifti1Pair(samples("int16", SHAPE), OBLIQUE), os.path.join(out, "pair.hdr"))
refused.append(dict(path="pair.hdr", where="byte 344", words=["ni1", ".hdr/.img"]))

real = None
if len(sys.argv) > 2:
    img = nib.load(sys.argv[2])
    data = img.get_fdata()
    data.flatten(order="F").astype("<f8").tofile(os.path.join(out, "real.f64"))
    real = dict(dims=list(data.shape), positions=positions(img.affine[:3, 3], img.affine[:3, :3].T, data.shape),
                dtype=img.get_data_dtype().name, sform_code=int(img.header["sform_code"]))
write_manifest(out, entries, refused=refused, real=real, nibabel=nib.__version__)
