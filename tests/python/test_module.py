"""The Python module against the command: the same numbers bit for bit, errors as exceptions,
arrays that outlive their result, the GIL released during a run, and the examples."""

import gc
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import granpile

BINARY = os.environ["GRANPILE_BINARY"]
SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SMALL = "[pile]\nL = 20\n[contact]\nfriction = 0.5\n"


def read_csv(path):
    with open(path, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, k] for k, n in enumerate(names)}


@pytest.fixture
def scenario_file(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    return path


def test_the_module_gives_the_commands_numbers_bit_for_bit(scenario_file, tmp_path):
    subprocess.run([BINARY, "run", str(scenario_file), "--out", str(tmp_path / "cli")],
                   check=True, capture_output=True)
    cli = read_csv(tmp_path / "cli" / "particles.csv")
    result = granpile.run(granpile.Scenario.from_file(str(scenario_file)))
    for name in ("x", "z", "vx", "omega", "Sxx", "Szz", "Sxz", "Szx"):
        assert np.array_equal(result.particles[name], cli[name]), name
    contacts = read_csv(tmp_path / "cli" / "contacts.csv")
    assert np.array_equal(result.contacts["fn"], contacts["fn"])
    assert np.array_equal(result.contacts["ft"], contacts["ft"])
    # The same writers: save() writes the command's files.
    result.save(str(tmp_path / "py"))
    for name in ("particles.csv", "contacts.csv", "rows.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert result.summary["n_particles"] == len(cli["x"])


def test_a_dict_is_the_same_scenario_as_its_file(scenario_file):
    a = granpile.run(granpile.Scenario.from_file(str(scenario_file)))
    b = granpile.run(granpile.Scenario.from_dict({"pile": {"L": 20}, "contact": {"friction": 0.5}}))
    assert np.array_equal(a.particles["Szz"], b.particles["Szz"])


def test_bad_scenarios_are_python_exceptions_naming_the_key(tmp_path):
    with pytest.raises(granpile.InputError, match="pile.L must be in") as error:
        granpile.Scenario.from_dict({"pile": {"L": 2}})
    assert error.value.key == "pile.L"
    with pytest.raises(granpile.InputError, match="unknown key 'pile.size'"):
        granpile.Scenario.from_dict({"pile": {"size": 10}})
    with pytest.raises(granpile.InputError, match="relax.method") as error:
        granpile.run(granpile.Scenario.from_dict({"contact": {"friction": 0.5},
                                                  "relax": {"method": "newton"}}))
    assert error.value.key == "relax.method"
    with pytest.raises(granpile.InputError, match="missing.toml") as error:
        granpile.Scenario.from_file(str(tmp_path / "missing.toml"))
    assert error.value.key is None
    with pytest.raises(TypeError, match="pile.L"):
        granpile.Scenario.from_dict({"pile": {"L": object()}})
    assert issubclass(granpile.InputError, ValueError)


def test_arrays_stay_valid_and_read_only_after_the_result_is_gone():
    result = granpile.run(granpile.Scenario.from_dict({"pile": {"L": 20}}))
    particles, kept = result.particles, result.particles["Szz"].copy()
    del result
    gc.collect()
    assert np.array_equal(particles["Szz"], kept)
    with pytest.raises(ValueError):
        particles["Szz"][0] = 1.0


def test_a_run_releases_the_gil_and_calls_its_progress():
    counted = [0]
    running = threading.Event()

    def count():
        while not running.is_set():
            pass
        while running.is_set():
            counted[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    running.set()
    before = counted[0]
    granpile.run(granpile.Scenario.from_dict({"pile": {"L": 150}}))
    during = counted[0] - before
    running.clear()
    worker.join()
    assert during > 1000  # the thread counted while the run held no GIL
    checks = []
    stopped = granpile.run(granpile.Scenario.from_dict({"pile": {"L": 40}}),
                           progress=lambda c: checks.append(c["step"]) or len(checks) < 3)
    assert len(checks) == 3
    assert stopped.summary["converged"] is False


def test_ensemble_and_fields():
    e = granpile.ensemble(granpile.Scenario.from_dict(
        {"pile": {"L": 20}, "disorder": {"size": 0.03}, "relax": {"method": "fire"}}),
        realisations=3)
    assert e["realisations"] == 3
    assert np.all(e["Szz_se"][e["row"] == 1] > 0)
    result = granpile.run(granpile.Scenario.from_dict(
        {"pile": {"L": 20}, "relax": {"method": "newton", "residual": 1e-11}}))
    f = granpile.fields(result, width=2.0)
    assert f["Szz"].shape == f["x"].shape
    g = 9.81
    assert np.max(np.hypot(f["balance_x"], f["balance_z"])) < 1e-9 * np.max(f["density"]) * g


@pytest.mark.parametrize("example", ["fig2.py", "disorder_ensemble.py"])
def test_the_examples_run_from_the_command_line(example, tmp_path):
    out = tmp_path / "figure.png"
    subprocess.run([sys.executable, os.path.join(SOURCE, "examples", example), str(out)],
                   check=True, capture_output=True, env=os.environ)
    assert out.stat().st_size > 10000
