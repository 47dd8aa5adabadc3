"""Plots and VTK files of small piles (L = 10): sizes, content, and errors that name the file.

Run by ctest with GRANPILE_BINARY set to the granpile executable.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

import matplotlib.image as mpimg
import numpy as np

BINARY = os.environ.get("GRANPILE_BINARY", "granpile")
SCRIPT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python")
DPI = 150


def granpile(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, check=False)


def read_csv(path):
    with open(path, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, k] for k, n in enumerate(names)}


class SmallRuns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="granpile_py_")
        scenario = os.path.join(cls.tmp, "small.toml")
        with open(scenario, "w", encoding="utf-8") as f:
            f.write("[pile]\nL = 10\n[relax]\nresidual = 1e-3\n")
        for name, e in (("linear", "0"), ("hertz", "0.5")):
            result = granpile("run", scenario, "--set", f"contact.e={e}",
                              "--out", os.path.join(cls.tmp, name))
            assert result.returncode == 0, result.stderr
        result = granpile("run", scenario, "--set", "contact.e=1", "--set", 'pile.shape="polygon"',
                          "--set", 'pile.polygon_size="inscribed"', "--set", "pile.angle=15",
                          "--out", os.path.join(cls.tmp, "polygon"))
        assert result.returncode == 0, result.stderr
        for mu in ("0.1", "0.5"):
            result = granpile("run", scenario, "--set", f"contact.friction={mu}",
                              "--out", os.path.join(cls.tmp, f"friction{mu}"))
            assert result.returncode == 0, result.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def assertPicture(self, path, width_in, height_in):
        self.assertTrue(os.path.isfile(path), path)
        image = mpimg.imread(path)
        self.assertEqual(image.shape[:2], (round(height_in * DPI), round(width_in * DPI)), path)
        colours = np.unique(image.reshape(-1, image.shape[2]), axis=0)
        self.assertGreater(len(colours), 1, f"{path} is blank")

    def test_plot_draws_every_single_run_figure(self):
        out = os.path.join(self.tmp, "plots")
        result = granpile("plot", os.path.join(self.tmp, "linear"), "--row", "2",
                          "--field", "phi", "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertPicture(os.path.join(out, "contact_network.png"), 10, 5)
        self.assertPicture(os.path.join(out, "row2_profiles.png"), 11, 4.5)
        self.assertPicture(os.path.join(out, "row2_principal_axes.png"), 14, 4.2)
        self.assertPicture(os.path.join(out, "field_phi.png"), 10, 5)

    def test_polygon_run_has_its_cells_and_is_drawn_as_polygons(self):
        folder = os.path.join(self.tmp, "polygon")
        particles = read_csv(os.path.join(folder, "particles.csv"))
        self.assertTrue(np.all(particles["shape"] == 0))
        self.assertTrue(np.allclose(particles["angle"], np.pi / 12, atol=1e-6))
        piece = ET.parse(os.path.join(folder, "polygons.vtu")).getroot().find(".//Piece")
        n = len(particles["id"])
        self.assertEqual(int(piece.get("NumberOfCells")), n)
        self.assertEqual(int(piece.get("NumberOfPoints")), 12 * n)
        types = [a for a in piece.iter("DataArray") if a.get("Name") == "types"][0]
        self.assertEqual(set(types.text.split()), {"7"})  # VTK_POLYGON
        sys.path.insert(0, SCRIPT_DIR)
        from granpile_run import Run  # noqa: E402
        run = Run(folder)
        outline = run.outline(0)
        self.assertEqual(outline.shape, (12, 2))
        # The body-frame vertices turned by the angle: every vertex at the circumradius.
        radius = np.hypot(outline[:, 0] - particles["x"][0], outline[:, 1] - particles["z"][0])
        self.assertTrue(np.allclose(radius, 0.75e-3 / np.cos(np.pi / 12)))
        out = os.path.join(self.tmp, "polygon_plots")
        result = granpile("plot", folder, "--field", "Szz", "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertPicture(os.path.join(out, "field_Szz.png"), 10, 5)

    def test_reproduction_figures_and_report(self):
        result = subprocess.run([sys.executable, os.path.join(SCRIPT_DIR, "reproduce_report.py"),
                                 self.tmp, "--runs", "linear", "hertz"],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        for stem, size in (("fig1_contact_network", (12, 5)), ("fig2_stress_components", (12, 4.8)),
                           ("fig3_principal_axes", (15, 4.5)), ("fig4_stress_field", (11, 8.4))):
            self.assertPicture(os.path.join(self.tmp, stem + ".png"), *size)
            ET.parse(os.path.join(self.tmp, stem + ".svg"))  # well-formed SVG
        with open(os.path.join(self.tmp, "report.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertEqual(page.count("data:image/png;base64,"), 4)
        with open(os.path.join(self.tmp, "report.md"), encoding="utf-8") as f:
            report = f.read()
        for needle in ("Σ_row1 S_zz ΔX", "centre S_xx/S_zz", "horizontal open / closed",
                       "## Figure 3"):
            self.assertIn(needle, report)

    def test_reproduction_report_compares_the_frictional_piles(self):
        out = os.path.join(self.tmp, "with_friction")
        os.makedirs(out)
        for name in ("linear", "hertz", "friction0.1", "friction0.5"):
            os.symlink(os.path.join(self.tmp, name), os.path.join(out, name))
        result = subprocess.run([sys.executable, os.path.join(SCRIPT_DIR, "reproduce_report.py"),
                                 out, "--runs", "linear", "hertz",
                                 "--friction", "friction0.5", "friction0.1"],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertPicture(os.path.join(out, "fig5_friction_row1.png"), 12, 4.8)
        self.assertPicture(os.path.join(out, "fig6_friction_network.png"), 12, 5.4)
        with open(os.path.join(out, "report.md"), encoding="utf-8") as f:
            report = f.read()
        for needle in ("## Figure 6: contact network with friction", "| μ = 0 | μ = 0.1 | μ = 0.5 |",
                       "sliding contacts", "S_xx/S_zz falls from"):
            self.assertIn(needle, report)

    def test_particles_vtu_matches_particles_csv(self):
        run = os.path.join(self.tmp, "hertz")
        csv = read_csv(os.path.join(run, "particles.csv"))
        rows = read_csv(os.path.join(run, "rows.csv"))
        piece = ET.parse(os.path.join(run, "particles.vtu")).find("UnstructuredGrid/Piece")
        n = len(csv["id"])
        self.assertEqual(int(piece.get("NumberOfPoints")), n)
        self.assertEqual(int(piece.get("NumberOfCells")), n)
        arrays = {a.get("Name"): np.array(a.text.split(), dtype=float)
                  for a in piece.iter("DataArray")}
        points = arrays["Points"].reshape(n, 3)
        np.testing.assert_array_equal(points[:, 0], csv["x"])
        np.testing.assert_array_equal(points[:, 1], csv["z"])
        stress = arrays["stress"].reshape(n, 9)
        np.testing.assert_array_equal(stress[:, 0], csv["Sxx"])
        np.testing.assert_array_equal(stress[:, 1], csv["Sxz"])
        np.testing.assert_array_equal(stress[:, 3], csv["Szx"])
        np.testing.assert_array_equal(stress[:, 4], csv["Szz"])
        np.testing.assert_array_equal(arrays["phi_deg"], rows["phi_deg"])
        np.testing.assert_array_equal(arrays["Smax"], rows["Smax"])
        np.testing.assert_array_equal(arrays["fixed"], csv["fixed"])
        np.testing.assert_allclose(arrays["diameter"], 1.5e-3, rtol=1e-15)
        np.testing.assert_array_equal(arrays["velocity"].reshape(n, 3)[:, 1], csv["vz"])

    def test_contacts_vtu_matches_contacts_csv(self):
        run = os.path.join(self.tmp, "linear")
        csv = read_csv(os.path.join(run, "contacts.csv"))
        piece = ET.parse(os.path.join(run, "contacts.vtu")).find("UnstructuredGrid/Piece")
        m = len(csv["i"])
        self.assertGreater(m, 0)
        self.assertEqual(int(piece.get("NumberOfCells")), m)
        self.assertEqual(int(piece.get("NumberOfPoints")), len(read_csv(
            os.path.join(run, "particles.csv"))["id"]))
        arrays = {a.get("Name"): np.array(a.text.split(), dtype=float)
                  for a in piece.iter("DataArray")}
        lines = arrays["connectivity"].reshape(m, 2)
        np.testing.assert_array_equal(lines[:, 0], csv["i"])
        np.testing.assert_array_equal(lines[:, 1], csv["j"])
        np.testing.assert_array_equal(arrays["types"], 3)
        np.testing.assert_array_equal(arrays["fn"], csv["fn"])
        np.testing.assert_array_equal(arrays["overlap"], csv["overlap"])

    def broken_copy(self, name, mutate):
        broken = os.path.join(self.tmp, f"broken_{name}")
        shutil.rmtree(broken, ignore_errors=True)
        shutil.copytree(os.path.join(self.tmp, "linear"), broken)
        mutate(os.path.join(broken, name))
        return broken

    def test_plot_names_a_missing_file(self):
        broken = self.broken_copy("contacts.csv", os.remove)
        result = granpile("plot", broken, "--out", os.path.join(self.tmp, "never"))
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("contacts.csv", result.stderr)
        self.assertIn("not found", result.stderr)

    def test_plot_names_a_corrupt_file(self):
        def corrupt(path):
            with open(path, "a", encoding="utf-8") as f:
                f.write("1,2,three\n")
        for name in ("rows.csv", "particles.csv"):
            result = granpile("plot", self.broken_copy(name, corrupt))
            self.assertNotEqual(result.returncode, 0, name)
            self.assertIn(name, result.stderr)

        def truncate_json(path):
            with open(path, "r+", encoding="utf-8") as f:
                f.truncate(20)
        result = granpile("plot", self.broken_copy("summary.json", truncate_json))
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("summary.json", result.stderr)

    def test_plot_gives_one_line_for_a_binary_file_or_an_unwritable_folder(self):
        def binary(path):
            with open(path, "wb") as f:
                f.write(b"\xff\xfe\x00 not text")
        for name in ("rows.csv", "summary.json"):
            result = granpile("plot", self.broken_copy(name, binary))
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertIn(name, result.stderr)
            self.assertEqual(result.stderr.count("\n"), 1, result.stderr)
        result = granpile("plot", os.path.join(self.tmp, "linear"), "--out", "/proc/no-such-folder")
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("/proc/no-such-folder", result.stderr)
        self.assertEqual(result.stderr.count("\n"), 1, result.stderr)


def granpile_ok(test, *args):
    """Runs granpile and fails `test` unless it exits 0."""
    result = granpile(*args)
    test.assertEqual(result.returncode, 0, result.stderr)
    return result


def scratch_scenario(test, text):
    """A temporary folder, removed after `test`, holding pile.toml with `text`."""
    tmp = tempfile.mkdtemp(prefix="granpile_py_")
    test.addCleanup(shutil.rmtree, tmp)
    scenario = os.path.join(tmp, "pile.toml")
    with open(scenario, "w", encoding="utf-8") as f:
        f.write(text)
    return tmp, scenario


class Ensembles(unittest.TestCase):
    """An ensemble folder: its figures, and the contrast C against a brute-force recomputation."""

    def test_plot_draws_the_ensemble_and_its_realisations(self):
        tmp, scenario = scratch_scenario(
            self, '[pile]\nL = 20\n[disorder]\nsize = 0.03\n[relax]\nmethod = "fire"\n')
        ens, mono = os.path.join(tmp, "ens"), os.path.join(tmp, "mono")
        granpile_ok(self, "ensemble", scenario, "--realisations", "5", "--out", ens)
        granpile_ok(self, "run", scenario, "--set", "disorder.size=0", "--out", mono)
        granpile_ok(self, "plot", ens, "--reference", mono)
        SmallRuns.assertPicture(self, os.path.join(ens, "ensemble_row1.png"), 8, 4.5)
        SmallRuns.assertPicture(self, os.path.join(ens, "ensemble_realisations_row1.png"), 8, 4.5)

        sys.path.insert(0, SCRIPT_DIR)
        from granpile_ensemble import Ensemble
        contrast, error = Ensemble(ens).centre_contrast(1)
        rows = [read_csv(os.path.join(ens, f"realisation-{s}", "rows.csv")) for s in range(1, 6)]
        row1 = [r["row"] == 1 for r in rows]
        x = rows[0]["X"][row1[0]]
        mean = np.mean([r["Szz"][m] for r, m in zip(rows, row1)], axis=0)
        centre = np.abs(x - 0.5) < 0.05
        flank = (np.abs(x - 0.5) >= 0.1) & (np.abs(x - 0.5) < 0.2)
        self.assertAlmostEqual(contrast, mean[centre].mean() / mean[flank].mean(), places=12)
        self.assertGreater(error, 0.0)


class Vacancies(unittest.TestCase):
    """A holed pile against the intact one: grains matched site by site, the shadow map, and
    the grains that carry nothing from above (none on the intact lattice)."""

    def test_vacancy_shadow_and_unsupported_grains(self):
        tmp, scenario = scratch_scenario(self, '[pile]\nL = 20\n[relax]\nmethod = "fire"\n')
        intact, holed = os.path.join(tmp, "intact"), os.path.join(tmp, "holed")
        granpile_ok(self, "run", scenario, "--out", intact)
        granpile_ok(self, "run", scenario, "--set", "pile.vacancies=[[3, 4]]", "--out", holed)
        granpile_ok(self, "plot", holed, "--reference", intact)
        SmallRuns.assertPicture(self, os.path.join(holed, "delta_Szz.png"), 10, 5)
        SmallRuns.assertPicture(self, os.path.join(holed, "arches.png"), 10, 5)

        sys.path.insert(0, SCRIPT_DIR)
        import granpile_figures as figures
        from granpile_run import Run
        a, b = Run(intact), Run(holed)
        self.assertEqual(len(figures.unsupported_from_above(a)), 0)
        match = figures.matched_to(b, a)
        self.assertTrue(np.all(match >= 0))
        self.assertEqual(len(set(match)), len(match))
        missing = sorted(set(range(len(a.particles["x"]))) - set(match))
        self.assertEqual(len(missing), 1)
        self.assertEqual(int(a.particles["layer"][missing[0]]), 3)

        # The site lost is the vacancy's: row 3, site 4.
        self.assertEqual(int(a.rows["index"][missing[0]]), 4)


class DisorderReport(unittest.TestCase):
    """granpile reproduce --disorder on the L = 30 pile with 3 realisations per ensemble: its
    figures, and a report whose numbers obey the sum rule (a hole takes exactly one grain's
    weight off row 1)."""

    def test_reproduce_disorder_writes_the_figures_and_report(self):
        tmp = tempfile.mkdtemp(prefix="granpile_py_")
        self.addCleanup(shutil.rmtree, tmp)
        shipped = os.path.join(SCRIPT_DIR, "..", "scenarios", "disorder")
        for law in ("linear", "hertz"):
            with open(os.path.join(shipped, f"{law}.toml"), encoding="utf-8") as f:
                text = f.read().replace("L = 100", "L = 30")
            with open(os.path.join(tmp, f"{law}.toml"), "w", encoding="utf-8") as f:
                f.write(text)
        out = os.path.join(tmp, "out")
        granpile_ok(self, "reproduce", "--disorder", "--scenarios", tmp, "--out", out,
                    "--realisations", "3")
        for stem, size in (("disorder_row1", (14, 4.2)), ("disorder_realisations", (8, 4.5)),
                           ("disorder_network", (12, 5)), ("vacancy_row1", (13, 4.2)),
                           ("vacancy_field", (12, 5))):
            SmallRuns.assertPicture(self, os.path.join(out, stem + ".png"), *size)
        with open(os.path.join(out, "report-disorder.html"), encoding="utf-8") as f:
            self.assertEqual(f.read().count("data:image/png;base64,"), 5)
        with open(os.path.join(out, "report-disorder.md"), encoding="utf-8") as f:
            report = f.read()
        self.assertIn("C ± bootstrap s.e.", report)
        vacancy_rows = [line for line in report.splitlines()
                        if line.startswith("| linear |") or line.startswith("| hertz |")]
        self.assertEqual(len(vacancy_rows), 6)
        for line in vacancy_rows:
            self.assertEqual(line.split("|")[6].strip(), "-1.000", line)


if __name__ == "__main__":
    unittest.main()
