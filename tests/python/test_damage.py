"""damage.py on synthetic particle field files (written here with h5py): binning keeps the max
through the width, the PNG shows the damaged band, --times picks the nearest frame, fragments
are outlined only with fragments.csv plus a per-particle 'fragment' id, bad files exit 2."""
import io
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "postprocess"))
sys.path.insert(0, HERE)

import h5py  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

import damage  # noqa: E402
import rcpost  # noqa: E402
import synthetic_runs as syn  # noqa: E402

H = 0.01  # lattice spacing of the synthetic beam (1200 x 100 x 150 mm: 18000 particles)
VIRIDIS_TOP = np.array([0.993, 0.906, 0.144])  # viridis(1.0): damage 1


def band(x):
    """Fully damaged 40 mm band at midspan on ONE y-layer only, zero elsewhere."""
    d = np.zeros(len(x))
    d[(np.abs(x[:, 0] - 0.6) < 0.02) & (np.abs(x[:, 1] - 0.055) < 1e-6)] = 1.0
    return d


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = rcpost.run_cli("damage", damage.main, argv)
        except SystemExit as exc:
            rc = exc.code
    return rc, out.getvalue(), err.getvalue()


def top_pixels(png):
    img = mpimg.imread(png)[..., :3]
    img = img[:, : int(0.9 * img.shape[1])]  # the field only: the colour bar sits at the right edge
    return int(np.sum(np.all(np.abs(img - VIRIDIS_TOP) < 0.04, axis=-1)))


def red_pixels(png):
    img = mpimg.imread(png)[..., :3]
    return int(np.sum((img[..., 0] > 0.9) & (img[..., 1] < 0.2) & (img[..., 2] < 0.2)))


class Binning(unittest.TestCase):
    def test_spacing_of_a_lattice(self):
        xs = np.arange(0.5 * H, 1.2, H)
        ys = np.arange(0.5 * H, 0.1, H)
        zs = np.arange(0.5 * H, 0.15, H)
        x0 = np.array(np.meshgrid(xs, ys, zs, indexing="ij")).reshape(3, -1).T
        self.assertAlmostEqual(rcpost.estimate_spacing(x0), H, delta=1e-9)

    def test_max_through_width(self):
        # 3 particles stacked in y at the same (x, z): the bin shows the largest value
        a = np.array([0.0, 0.0, 0.0, 0.01])
        b = np.array([0.0, 0.0, 0.0, 0.0])
        v = np.array([0.1, 0.7, 0.3, 0.2])
        grid, ext = rcpost.project_max(a, b, v, 0.01)
        self.assertEqual(grid.shape, (1, 2))
        np.testing.assert_allclose(grid[0], [0.7, 0.2])
        np.testing.assert_allclose(ext, (-0.005, 0.015, -0.005, 0.005))

    def test_empty_bins_are_nan(self):
        grid, _ = rcpost.project_max(np.array([0.0, 0.03]), np.array([0.0, 0.0]), np.array([1.0, 0.5]), 0.01)
        self.assertEqual(grid.shape, (1, 4))
        self.assertTrue(np.isnan(grid[0, 1]) and np.isnan(grid[0, 2]))


class DamagePlot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "I3-N")
        syn.write_fields(cls.dir, [(0, 0.0, lambda x: np.zeros(len(x))), (1, 0.010, lambda x: 0.5 * band(x)),
                                   (2, 0.020, band)], h=H, squeeze_side=True)
        cls.rc, cls.out, cls.err = call([cls.dir, "--times", "0.2", "11"])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_outputs_and_nearest_frames(self):
        self.assertEqual(self.rc, 0, self.err)
        self.assertIn("damage_final.png (frame 00002, t = 20.000 ms)", self.out)
        self.assertIn("damage_t0.2ms.png (frame 00000, t = 0.000 ms)", self.out)
        self.assertIn("damage_t11ms.png (frame 00001, t = 10.000 ms)", self.out)

    def test_final_frame_shows_the_band(self):
        # the band is on one y-layer of ten: without the max through the width it would be averaged away
        n_top = top_pixels(os.path.join(self.dir, "damage_final.png"))
        self.assertGreater(n_top, 500)
        self.assertEqual(top_pixels(os.path.join(self.dir, "damage_t0.2ms.png")), 0)  # undamaged frame
        self.assertEqual(top_pixels(os.path.join(self.dir, "damage_t11ms.png")), 0)   # damage 0.5 there
        img = mpimg.imread(os.path.join(self.dir, "damage_final.png"))[..., :3]
        self.assertGreater(len(np.unique(img.reshape(-1, 3), axis=0)), 50)  # colour bar, axes, field

    def test_fragments_outlined(self):
        d = os.path.join(self.tmp.name, "frag")
        syn.write_fields(d, [(3, 0.03, band)], h=H, fragment=True)
        rc, _, err = call([d, "--out", os.path.join(d, "nofrag.png")])
        self.assertEqual(rc, 0, err)
        self.assertEqual(red_pixels(os.path.join(d, "nofrag.png")), 0)  # no fragments.csv: not drawn
        with open(os.path.join(d, "fragments.csv"), "w") as f:
            f.write("time_s,fragment,count,mass_kg,cx_m,cy_m,cz_m,speed_mps,rel_speed_mps\n0.03,1,40,0.094,0.6,0.05,0.01,1.3,1.1\n")
        rc, _, err = call([d, "--out", os.path.join(d, "frag.png")])
        self.assertEqual(rc, 0, err)
        self.assertGreater(red_pixels(os.path.join(d, "frag.png")), 20)

    def test_bin_size_from_model_json(self):
        d = os.path.join(self.tmp.name, "model")
        os.makedirs(d)
        self.assertIsNone(damage.model_spacing(d))
        with open(os.path.join(d, "model.json"), "w") as f:
            f.write('{"concrete": {"spacing_m": 0.005, "lattice_spacing_m": [0.005, 0.0049, 0.0051]}}')
        self.assertEqual(damage.model_spacing(d), (0.005, 0.0051))

    def test_missing_dataset_fails_without_png(self):
        d = os.path.join(self.tmp.name, "nodamage")
        syn.write_fields(d, [(0, 0.0, band)], h=0.05)
        path = os.path.join(d, "fields", "particles_00000.h5")
        with h5py.File(path, "a") as f:
            del f["particles/damage"]
        rc, _, err = call([d])
        self.assertEqual(rc, 2)
        self.assertIn(path + ": dataset particles/damage missing", err)
        self.assertEqual(err.count("\n"), 1)
        self.assertFalse(os.path.exists(os.path.join(d, "damage_final.png")))

    def test_no_fields_and_bad_file(self):
        d = os.path.join(self.tmp.name, "nofields")
        os.makedirs(d)
        rc, _, err = call([d])
        self.assertEqual(rc, 2)
        self.assertIn("folder not found (no field output)", err)
        os.makedirs(os.path.join(d, "fields"))
        with open(os.path.join(d, "fields", "particles_00000.h5"), "w") as f:
            f.write("not hdf5")
        rc, _, err = call([d])
        self.assertEqual(rc, 2)
        self.assertIn("cannot open as HDF5", err)
        self.assertEqual(os.listdir(d), ["fields"])




class CscmBranches(unittest.TestCase):
    """--field picks CSCM's brittle or ductile damage: the picture shows that field's band, and a
    run without the field stops with a message naming it and writes nothing."""

    def test_brittle_band_and_missing_ductile(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = os.path.join(tmp, "I2-N")
            syn.write_fields(d, [(0, 0.0, lambda x: np.zeros(len(x)))], h=H, extra={"damage_brittle": band})
            rc, out, err = call([d, "--field", "damage_brittle", "--out", os.path.join(tmp, "b.png")])
            self.assertEqual(rc, 0, err)
            self.assertGreater(top_pixels(os.path.join(tmp, "b.png")), 20)
            rc, out, err = call([d, "--out", os.path.join(tmp, "d.png")])  # default: the applied damage, zero here
            self.assertEqual(rc, 0, err)
            self.assertEqual(top_pixels(os.path.join(tmp, "d.png")), 0)
            rc, out, err = call([d, "--field", "damage_ductile", "--out", os.path.join(tmp, "c.png")])
            self.assertEqual(rc, 2)
            self.assertIn("particles/damage_ductile missing", err)
            self.assertFalse(os.path.exists(os.path.join(tmp, "c.png")))

if __name__ == "__main__":
    unittest.main()
