#!/usr/bin/env python3
"""Regenerates the small lattice files of this folder (the reliability tests'
truncation and mutation inputs and the fuzzers' seeds) from the writer scripts
of tests/mesh/writers, i.e. written by pynrrd, nibabel and VTK. Run with the
test venv: .venv/bin/python3 tests/data/lattice/make_samples.py"""
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
WRITERS = os.path.join(HERE, "..", "..", "mesh", "writers")
KEEP = {
    "nrrd_files.py": ["int16_raw_big.nrrd", "float32_gzip_little.nrrd", "uint8_ascii_little.nrrd", "directions.nrrd",
                      "axis_mins.nrrd"],
    "nifti_files.py": ["int16_little.nii", "float32_big.nii.gz", "qform.nii", "scaled.nii"],
    "vtk_xml_files.py": ["vti_ascii.vti", "vti_binary_zlib_blocks.vti", "vti_appended_raw.vti",
                         "vti_appended_base64_zlib_blocks_big.vti", "wavelet_pieces.vti", "vtr_ascii.vtr",
                         "vtr_appended_raw_zlib_uint64_big.vtr", "vtr_binary.vtr"],
}

with tempfile.TemporaryDirectory() as tmp:
    for script, names in KEEP.items():
        out = os.path.join(tmp, script)
        subprocess.run([sys.executable, os.path.join(WRITERS, script), out], check=True)
        for name in names:
            shutil.copy(os.path.join(out, name), os.path.join(HERE, name))


def rle(plane):
    """vtkSLCReader's run-length code: runs of up to 127 equal bytes, or literal stretches."""
    code, i = bytearray(), 0
    while i < len(plane):
        run = 1
        while i + run < len(plane) and run < 127 and plane[i + run] == plane[i]:
            run += 1
        if run >= 3:
            code += bytes([run, plane[i]])
        else:
            run = 1
            while i + run < len(plane) and run < 127 and plane[i + run] != plane[i + run - 1]:
                run += 1
            code += bytes([0x80 | run]) + bytes(plane[i:i + run])
        i += run
    return bytes(code) + b"\0"


nx, ny, nz = 6, 5, 4
values = bytes((0 if (x + y) % 4 == 0 else 40 * z + 3 * x + y) % 256 for z in range(nz) for y in range(ny) for x in range(nx))
slc = bytearray(f"11111\n{nx} {ny} {nz} 8\n0.5 1.0 2.0\n1 6 0 1\n2 2 X".encode()) + bytes(12)
for z in range(nz):
    code = rle(values[z * nx * ny:(z + 1) * nx * ny])
    slc += f"{len(code)} X".encode() + code
with open(os.path.join(HERE, "rle.slc"), "wb") as f:
    f.write(slc)
