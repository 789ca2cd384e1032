"""tools/tet_split.py: vkvr's cell split, reproduced for VTK, keeps volume and conformity."""

import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "tools"))

import tet_split  # noqa: E402


def volumes(points, tets):
    p = points[tets]
    return np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0]) / 6.0


def faces(tets):
    return {tuple(sorted(f)) for t in tets for f in ((t[0], t[1], t[2]), (t[0], t[1], t[3]),
                                                    (t[0], t[2], t[3]), (t[1], t[2], t[3]))}


class TetSplitTest(unittest.TestCase):
    def setUp(self):
        # Two unit cubes sharing the face x = 1 under an affine map of determinant det (planar faces,
        # so each hex's volume is det exactly), ids permuted so the apex varies.
        rng = np.random.default_rng(3)
        grid = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1, 2)], float)
        self.affine = np.eye(3) + rng.uniform(-0.3, 0.3, (3, 3))
        self.det = np.linalg.det(self.affine)
        grid = grid @ self.affine.T
        self.perm = rng.permutation(len(grid))
        self.points = np.empty_like(grid)
        self.points[self.perm] = grid
        gid = lambda x, y, z: self.perm[x + 3 * (y + 2 * z)]  # noqa: E731
        self.hexes = np.array([[gid(i, 0, 0), gid(i + 1, 0, 0), gid(i + 1, 1, 0), gid(i, 1, 0),
                                gid(i, 0, 1), gid(i + 1, 0, 1), gid(i + 1, 1, 1), gid(i, 1, 1)] for i in (0, 1)])

    def test_hexahedra_keep_their_volume_positively_oriented(self):
        tets, source, dropped = tet_split.split_cells(self.points, tet_split.VTK_HEXAHEDRON, self.hexes)
        self.assertEqual(dropped, 0)
        v = volumes(self.points, tets)
        self.assertTrue((v > 0).all())
        self.assertGreater(self.det, 0)
        for c in (0, 1):
            self.assertEqual((source == c).sum(), 6)  # a cone over the 3 quads away from the apex
            self.assertAlmostEqual(v[source == c].sum(), self.det, places=12)

    def test_shared_face_is_split_the_same_way_from_both_sides(self):
        tets, source, _ = tet_split.split_cells(self.points, tet_split.VTK_HEXAHEDRON, self.hexes)
        shared = set(self.hexes[0][[1, 2, 5, 6]])
        on_face = lambda fs: {f for f in fs if set(f) <= shared}  # noqa: E731
        left, right = on_face(faces(tets[source == 0])), on_face(faces(tets[source == 1]))
        self.assertEqual(len(left), 2)
        self.assertEqual(left, right)

    def test_flat_tets_are_dropped(self):
        points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)  # all in z = 0
        tets, _, dropped = tet_split.split_cells(points, tet_split.VTK_TETRA, [[0, 1, 2, 3]])
        self.assertEqual((len(tets), dropped), (0, 1))

    def test_voxel_is_a_reordered_hexahedron(self):
        cube = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
        tets, _, _ = tet_split.split_cells(cube, tet_split.VTK_VOXEL, [list(range(8))])
        self.assertAlmostEqual(volumes(cube, tets).sum(), 1.0, places=12)
        self.assertTrue((volumes(cube, tets) > 0).all())


if __name__ == "__main__":
    unittest.main()
