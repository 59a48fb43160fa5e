"""The Python module against the CLI: same numbers to the last digit, same
messages, vectorised evaluation equal to single calls. Run through CTest
(python_pytest) with PYTHONPATH=build/python, PKMDYN_CLI and PKMDYN_SOURCE_DIR."""
import json
import os
import subprocess

import numpy as np
import pytest

import pkmdyn

SRC = os.environ["PKMDYN_SOURCE_DIR"]
CLI = os.environ["PKMDYN_CLI"]
MEPAM = os.path.join(SRC, "configs", "mepam.yaml")
GOUGH = os.path.join(SRC, "configs", "gough-stewart.yaml")
EXCITATION = os.path.join(SRC, "configs", "trajectories", "excitation.yaml")


def cli(*args, cwd=None):
    return subprocess.run([CLI, *args], capture_output=True, text=True, cwd=cwd)


def read_csv(text):
    lines = text.strip().split("\n")
    return lines[0].split(","), np.array([[float(c) for c in l.split(",")] for l in lines[1:]])


def rotation(phi1, phi2, phi3):
    """B_R_P = Rz(phi1) Ry(phi2) Rx(phi3), row-major, one row of 9 per angle triple."""
    c1, s1, c2, s2, c3, s3 = np.cos(phi1), np.sin(phi1), np.cos(phi2), np.sin(phi2), np.cos(phi3), np.sin(phi3)
    return np.stack([c1 * c2, c1 * s2 * s3 - s1 * c3, c1 * s2 * c3 + s1 * s3,
                     s1 * c2, s1 * s2 * s3 + c1 * c3, s1 * s2 * c3 - c1 * s3,
                     -s2, c2 * s3, c2 * c3], axis=-1)


@pytest.fixture(scope="module")
def mepam():
    return pkmdyn.load(MEPAM)


def test_load_names_the_mechanism(mepam):
    assert mepam.name == "mepam"
    assert mepam.identifier == "mepam"
    assert mepam.source == MEPAM
    assert len(mepam.standard_parameters) == 100


@pytest.mark.parametrize("method,params", [("ki", "full"), ("noc", "base")])
def test_torques_equal_the_cli_csv_to_the_last_digit(mepam, tmp_path, method, params):
    res = mepam.torques(pkmdyn.paper_trajectory("A"), method=method, params=params)
    out = tmp_path / "t.csv"
    r = cli("torques", "--paper", "A", "--method", method, "--params", params, "--out", str(out))
    assert r.returncode == 0, r.stderr
    columns, values = read_csv(out.read_text())
    assert res.columns == columns
    assert res.values.dtype == np.float64
    assert res.values.shape == (201, len(columns))
    assert np.array_equal(res.values, values)


def test_torques_with_noise_equal_the_cli(mepam, tmp_path):
    tr = pkmdyn.load_trajectory(EXCITATION)
    res = mepam.torques(tr, params="base", noise=0.01, seed=7)
    r = cli("torques", "--trajectory", EXCITATION, "--params", "base", "--noise", "0.01", "--seed", "7")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(res.values, read_csv(r.stdout)[1])


def test_gough_stewart_torques_equal_the_cli(tmp_path):
    if not os.path.exists(GOUGH):
        pytest.skip("configs/gough-stewart.yaml is not in this tree")
    m = pkmdyn.load(GOUGH)
    trajectory = os.path.join(SRC, "configs", "trajectories", "gough-stewart.yaml")
    r = cli("torques", "--config", GOUGH, "--trajectory", trajectory, "--samples", "21")
    assert r.returncode == 0, r.stderr
    tr = pkmdyn.load_trajectory(trajectory)
    tr.samples = 21
    res = m.torques(tr)
    columns, values = read_csv(r.stdout)
    assert res.columns == columns
    assert np.array_equal(res.values, values)


def test_to_csv_writes_the_cli_text(mepam, tmp_path):
    res = mepam.torques(pkmdyn.paper_trajectory("B"))
    res.to_csv(str(tmp_path / "b.csv"))
    assert (tmp_path / "b.csv").read_text() == cli("torques", "--paper", "B").stdout


def test_base_parameters_are_those_of_the_cli(mepam):
    r = cli("baseparams", "--format", "json")
    assert r.returncode == 0, r.stderr
    want = json.loads(r.stdout)["parameters"]
    got = mepam.base_parameters()
    assert [p["name"] for p in got] == [p["name"] for p in want]
    assert [p["expression"] for p in got] == [p["expression"] for p in want]
    assert [p["value"] for p in got] == [p["value"] for p in want]
    assert len(got) == 28


def test_trajectories(tmp_path):
    a = pkmdyn.paper_trajectory("A")
    assert a.samples == 201 and a.duration > 0
    t = a.times()
    assert t.shape == (201,) and t[0] == 0.0 and t[-1] == a.duration
    e = pkmdyn.load_trajectory(EXCITATION)
    assert e.samples >= 2


def states(n):
    """n platform states along trajectory A's family, as (n, k) arrays in B."""
    rng = np.random.default_rng(5)
    phi = rng.uniform(-0.3, 0.3, (n, 3))
    p = np.column_stack([rng.uniform(-0.03, 0.03, n), rng.uniform(-0.03, 0.03, n), rng.uniform(0.22, 0.3, n)])
    return {"R": rotation(phi[:, 0], phi[:, 1], phi[:, 2]), "p": p,
            "v": rng.normal(0, 0.1, (n, 3)), "omega": rng.normal(0, 0.5, (n, 3)),
            "vdot": rng.normal(0, 1, (n, 3)), "omegadot": rng.normal(0, 5, (n, 3)), "wrench": np.zeros((n, 6))}


def test_vectorised_evaluation_equals_a_loop_of_single_calls(mepam):
    f = mepam.derive("pipeline_ki_base", mode="fixed")
    assert [i[0] for i in f.inputs] == ["R", "p", "v", "omega", "vdot", "omegadot", "wrench"]
    assert [o[0] for o in f.outputs] == ["q", "lambda", "tau"]
    s = states(10000)
    batch = f.evaluate(**s)
    assert batch["lambda"].shape == (10000, 6) and batch["status"].shape == (10000,)
    assert (batch["status"] == 0).all()
    for i in range(10000):
        one = f.evaluate(**{k: v[i] for k, v in s.items()})
        assert one["status"] == 0
        for name in ("q", "lambda", "tau"):
            assert np.array_equal(one[name], batch[name][i])


def test_evaluation_broadcasts_a_single_row_and_reports_statuses(mepam):
    f = mepam.derive("pipeline_ki_full")  # inertia mode: chi is an input
    s = states(5)
    s["chi"] = np.array(mepam.standard_parameters)
    r = f.evaluate(**s)
    assert r["tau"].shape == (5, 6)
    s["p"][2] = [0, 0, 2.0]  # far out of reach
    assert f.evaluate(**s)["status"][2] == -1


def test_counts(mepam):
    c = mepam.derive("idm_ki_base").counts
    report = json.loads(cli("report", "--format", "json").stdout)
    want = [x for x in report["functions"] if x["name"] == "idm_ki_base" and x["mode"] == "inertia"][0]
    assert (c["mul"], c["div"], c["add"]) == (want["mul"], want["div"], want["add"])


def test_compiled_pipeline_equals_the_interpreted_one(mepam):
    if not hasattr(pkmdyn, "compiled"):
        pytest.skip("built without generated/")
    s = states(1000)
    got = pkmdyn.compiled.pipeline_ki_base(**s)
    want = mepam.derive("pipeline_ki_base", mode="fixed").evaluate(**s)
    assert (got["status"] == 0).all()
    scale = np.abs(want["tau"]).max(axis=0)
    assert (np.abs(got["tau"] - want["tau"]).max(axis=0) <= 1e-12 * scale).all()


def test_compiled_function_evaluates_as_the_model(mepam):
    if not hasattr(pkmdyn, "compiled"):
        pytest.skip("built without generated/")
    s = states(1000)
    s["p"][7] = [0, 0, 2.0]  # far out of reach: both report it
    for name in ("pipeline_ki_base", "pipeline_noc_full"):
        f = mepam.derive(name, mode="fixed")
        c = pkmdyn.compiled.function(f)
        assert isinstance(c, pkmdyn.Function) and c.name == name and c.inputs == f.inputs and c.outputs == f.outputs
        want, got = f.evaluate(**s), c.evaluate(**s)
        assert np.array_equal(got["status"], want["status"]) and want["status"][7] == -1
        ok = want["status"] == 0
        for o, _, _ in f.outputs:
            scale = np.abs(want[o][ok]).max(axis=0)
            assert (np.abs(got[o][ok] - want[o][ok]).max(axis=0) <= 1e-14 * scale).all(), (name, o)


def test_compiled_function_refuses_a_model_of_other_arrays(mepam):
    if not hasattr(pkmdyn, "compiled"):
        pytest.skip("built without generated/")
    with pytest.raises(pkmdyn.InputError, match="^idm_ki_base: compiled code: input chi_base: the model takes it"):
        pkmdyn.compiled.function(mepam.derive("idm_ki_base"))  # inertia mode: chi_base is an input


def test_identification_from_a_numpy_array(mepam, tmp_path):
    tr = pkmdyn.load_trajectory(EXCITATION)
    data = mepam.torques(tr, params="base", noise=0.01, seed=7)
    r = mepam.identify(tr, data.values)
    assert r["rank"] == 28
    base = {p["name"]: p["value"] for p in mepam.base_parameters()}
    for p in r["parameters"]:
        assert p["config"] == base[p["name"]]
        if not p["poorly_excited"]:
            assert abs(p["estimate"] - p["config"]) <= 3 * p["std"], p["name"]
    # The CLI identifies the same from the same samples.
    csv = tmp_path / "e.csv"
    data.to_csv(str(csv))
    out = tmp_path / "id.yaml"
    run = cli("identify", "--data", str(csv), "--trajectory", EXCITATION, "--out", str(out))
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    for p in r["parameters"][:5]:
        assert "name: %s, estimate: %.17g," % (p["name"], p["estimate"]) in text


def test_simulate_open_loop_stops_early_with_the_samples(mepam, tmp_path):
    s = mepam.simulate(pkmdyn.paper_trajectory("A"), dt=2e-3)
    assert s.stop is not None and "t = " in s.stop
    assert s.values.shape[0] > 100 and s.columns[-1] == "status"
    assert (s.values[:-1, -1] == 0).all() and s.values[-1, -1] != 0
    run = cli("simulate", "--paper", "A", "--dt", "2e-3", "--out", str(tmp_path / "s.csv"))
    assert run.returncode == 4
    assert np.array_equal(read_csv((tmp_path / "s.csv").read_text())[1], s.values)


def test_simulate_computed_torque_runs_to_the_end(mepam):
    s = mepam.simulate(pkmdyn.paper_trajectory("B"), controller="computed-torque", duration=0.2,
                       offset=[0.005, 0, 0, 0, 0, 0])
    assert s.stop is None
    assert s.values.shape[0] == 201
    assert abs(s.values[-1, s.columns.index("e_px")]) < 0.005


def test_generation_in_one_session_is_deterministic_and_equals_generated(mepam):
    first = mepam.generate()
    second = pkmdyn.load(MEPAM).generate()
    assert first == second
    for name, text in first.items():
        with open(os.path.join(SRC, "generated", "mepam", name)) as f:
            assert text == f.read(), name


def test_bad_config_raises_the_cli_message_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(MEPAM).read().replace("gravity:", "gravityy:"))
    run = cli("torques", "--config", str(bad), "--paper", "A", "--out", str(tmp_path / "x.csv"), cwd=tmp_path)
    assert run.returncode == 2
    with pytest.raises(pkmdyn.InputError) as e:
        pkmdyn.load(str(bad))
    assert run.stderr == "pkmdyn: " + str(e.value) + "\n"
    assert sorted(os.listdir(tmp_path)) == ["bad.yaml"]


def test_bad_inputs_raise_input_error(mepam, tmp_path):
    missing = str(tmp_path / "missing.yaml")
    with pytest.raises(pkmdyn.InputError) as e:
        pkmdyn.load(missing)
    assert str(e.value) == missing + ": cannot read file: No such file or directory"
    assert cli("baseparams", "--config", missing).stderr == "pkmdyn: " + str(e.value) + "\n"
    with pytest.raises(pkmdyn.InputError, match="expected 'A' or 'B'"):
        pkmdyn.paper_trajectory("C")
    with pytest.raises(pkmdyn.InputError, match="--method: expected ki or noc"):
        mepam.torques(pkmdyn.paper_trajectory("A"), method="rne")
    with pytest.raises(pkmdyn.InputError, match="unknown function 'idm_xx'"):
        mepam.derive("idm_xx")
    f = mepam.derive("igm", mode="fixed")
    with pytest.raises(pkmdyn.InputError, match="igm: input R: expected shape"):
        f.evaluate(R=np.zeros(8), p=np.zeros(3))
    res = mepam.torques(pkmdyn.paper_trajectory("A"))
    with pytest.raises(pkmdyn.InputError, match="does not exist"):
        res.to_csv(str(tmp_path / "no" / "x.csv"))
    with pytest.raises(pkmdyn.InputError, match="expected an array of shape"):
        mepam.identify(pkmdyn.paper_trajectory("A"), np.zeros((10, 3)))
    assert os.listdir(tmp_path) == []


def test_unreachable_sample_raises_kinematics_error_with_the_cli_message(tmp_path):
    tr = pkmdyn.paper_trajectory("A")
    traj = tmp_path / "far.yaml"
    traj.write_text("trajectory:\n  duration: 1\n  samples: 3\n  offset: [0, 0, 0.6, 0, 0, 0]\n"
                    "  amplitude: [0, 0, 0, 0, 0, 0]\n  n: [1, 1, 1, 1, 1, 1]\n  phase: [0, 0, 0, 0, 0, 0]\n")
    with pytest.raises(pkmdyn.KinematicsError) as e:
        pkmdyn.load(MEPAM).torques(pkmdyn.load_trajectory(str(traj)))
    run = cli("torques", "--trajectory", str(traj))
    assert run.returncode == 3
    assert run.stderr == "pkmdyn: " + str(e.value) + "\n"
    assert "t = 0 s" in str(e.value) and "unreachable" in str(e.value)
    del tr
