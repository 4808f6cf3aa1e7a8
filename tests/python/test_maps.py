# SPDX-License-Identifier: MIT
"""Maps, segmentation and the region graph as arrays: views over the C++ buffers where the
storage allows (grid, labels, centre distances), copies otherwise."""
import gc
import os
import tempfile
import unittest

import numpy as np

from support import SHARED_MAPS, cli, magex


def read_pgm(path):
    """A binary PGM (P5, 8 bit) as a uint8 array."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    assert fields[0] == b"P5" and fields[3] == b"255", fields
    w, h = int(fields[1]), int(fields[2])
    return np.frombuffer(data[pos + 1:pos + 1 + w * h], dtype=np.uint8).reshape(h, w)


class GeneratedMap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.world = magex.generate_floorplan(seed=1)

    def test_the_grid_is_a_read_only_view_that_keeps_the_map_alive(self):
        world = magex.generate_floorplan(seed=2, width=60, height=50)
        grid = world.grid
        self.assertEqual(grid.shape, (50, 60))
        self.assertEqual(grid.dtype, np.uint8)
        self.assertFalse(grid.flags.writeable)
        self.assertFalse(grid.flags.owndata)
        self.assertEqual(int(grid.sum()), world.free_count)
        ascii_rows = world.to_ascii().splitlines()
        expected = np.array([[c == "." for c in row] for row in ascii_rows], dtype=np.uint8)
        del world
        gc.collect()
        np.testing.assert_array_equal(grid, expected)  # still valid: the view owns the map

    def test_the_grid_is_the_map_the_cli_writes(self):
        with tempfile.TemporaryDirectory() as out:
            cli("segment", "--out", out, "-q")
            expected = read_pgm(os.path.join(out, "map.pgm"))
        np.testing.assert_array_equal(self.world.grid, (expected == 255).astype(np.uint8))

    def test_labels_put_every_free_cell_in_one_segment(self):
        labels = self.world.labels
        self.assertEqual(labels.shape, self.world.grid.shape)
        self.assertEqual(labels.dtype, np.int32)
        self.assertFalse(labels.flags.owndata)
        free = self.world.grid == 1
        self.assertTrue(np.all(labels[free] >= 0))
        self.assertTrue(np.all(labels[~free] == -1))
        self.assertEqual(labels.max() + 1, self.world.num_nodes)
        counts = np.bincount(labels[free], minlength=self.world.num_nodes)
        np.testing.assert_array_equal(counts, self.world.node_cells)

    def test_every_centre_lies_in_its_own_segment(self):
        centres = self.world.node_centres
        self.assertEqual(centres.shape, (self.world.num_nodes, 2))
        np.testing.assert_array_equal(self.world.labels[centres[:, 1], centres[:, 0]],
                                      np.arange(self.world.num_nodes))

    def test_edges_weights_and_centre_distances(self):
        edges, w, d = self.world.edges, self.world.edge_weights, self.world.edge_distances
        self.assertEqual(edges.shape, (len(w), 2))
        self.assertGreater(len(w), self.world.num_nodes - 1)  # a connected graph
        self.assertTrue(np.all((w >= 0) & (w <= 1)))
        self.assertTrue(np.all(edges[:, 0] != edges[:, 1]))
        cd = self.world.centre_distance
        self.assertEqual(cd.shape, (self.world.num_nodes, self.world.num_nodes))
        self.assertFalse(cd.flags.owndata)
        np.testing.assert_array_equal(cd, cd.T)
        np.testing.assert_array_equal(np.diag(cd), 0)
        np.testing.assert_allclose(cd[edges[:, 0], edges[:, 1]], d)

    def test_the_scaled_laplacian_from_the_weights(self):
        n = self.world.num_nodes
        W = np.zeros((n, n))
        e = self.world.edges
        W[e[:, 0], e[:, 1]] = self.world.edge_weights
        W[e[:, 1], e[:, 0]] = self.world.edge_weights
        deg = W.sum(axis=1)
        inv = np.where(deg > 0, 1 / np.sqrt(np.where(deg > 0, deg, 1)), 0)
        L = np.eye(n) - inv[:, None] * W * inv[None, :]
        lam = np.linalg.eigvalsh(L).max()
        expected = 2 * L / lam - np.eye(n)
        dense = self.world.scaled_laplacian()
        np.testing.assert_allclose(dense, expected, atol=1e-9)
        rows, cols, values = self.world.scaled_laplacian(sparse=True)
        rebuilt = np.zeros((n, n))
        rebuilt[rows, cols] = values
        np.testing.assert_array_equal(rebuilt, dense)
        self.assertAlmostEqual(np.linalg.eigvalsh(dense).max(), 1.0, places=9)

    def test_the_same_seed_gives_the_same_map_and_another_seed_another(self):
        again = magex.generate_floorplan(seed=1)
        np.testing.assert_array_equal(again.grid, self.world.grid)
        np.testing.assert_array_equal(again.labels, self.world.labels)
        other = magex.generate_floorplan(seed=2)
        self.assertFalse(np.array_equal(other.grid, self.world.grid))


@unittest.skipUnless((SHARED_MAPS / "lab_f_scan.png").exists(),
                     f"the shared map {SHARED_MAPS / 'lab_f_scan.png'} is absent")
class SharedMap(unittest.TestCase):
    def test_a_png_with_crop_and_downsampling_is_the_map_the_cli_segments(self):
        path = str(SHARED_MAPS / "lab_f_scan.png")
        world = magex.load_map(path, crop=True, downsample=6)
        self.assertEqual(world.name, "lab_f_scan")
        with tempfile.TemporaryDirectory() as out:
            cli("segment", "--map", path, "--crop", "--downsample", "6", "--out", out, "-q")
            expected = read_pgm(os.path.join(out, "map.pgm"))
        np.testing.assert_array_equal(world.grid, (expected == 255).astype(np.uint8))
        full = magex.load_map(path, downsample=6)
        self.assertGreaterEqual(full.width, world.width)


if __name__ == "__main__":
    unittest.main()
