"""Results, modes, validation, warnings and errors of the Python API."""

import math
import pickle
import shutil
import sys
import warnings

import numpy as np
import pytest

import vbi


@pytest.fixture(scope="module")
def seed_run():
    return vbi.simulate(vbi.Case.seed())


def test_summary_and_shortcuts(seed_run):
    s = seed_run.summary
    assert s["speed_kmh"] == 72.0 and s["steps"] == len(seed_run.history["t_s"]) - 1
    assert seed_run.m_maxmax_n_m == s["m_maxmax_n_m"]
    assert 1.0 < s["daf_deflection"] < 2.0
    assert s["probes"][0]["x_m"] == 50.0
    assert "72.0 km/h" in repr(seed_run)


def test_history_frame_is_a_dataframe_with_pandas_else_a_clear_import_error(seed_run, monkeypatch):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="needs pandas"):
            seed_run.history_frame()
    else:
        df = seed_run.history_frame()
        assert list(df.columns) == list(seed_run.history)
        assert len(df) == len(seed_run.history["t_s"])
    monkeypatch.setitem(sys.modules, "pandas", None)  # as if pandas were not installed
    with pytest.raises(ImportError, match="pip install pandas"):
        seed_run.history_frame()
    with pytest.raises(ImportError, match="needs pandas"):
        seed_run.envelope_frame()


def test_results_pickle_and_still_write_the_files(seed_run, tmp_path):
    back = pickle.loads(pickle.dumps(seed_run))
    assert back.summary == seed_run.summary
    assert np.array_equal(back.history["deflection_50_m"], seed_run.history["deflection_50_m"])
    seed_run.write(tmp_path / "a")
    back.write(tmp_path / "b")
    for name in ["history.csv", "envelope.csv", "summary.json"]:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_write_refuses_a_full_folder_without_force(seed_run, tmp_path):
    seed_run.write(tmp_path / "out")
    with pytest.raises(vbi.UsageError):
        seed_run.write(tmp_path / "out")
    seed_run.write(tmp_path / "out", force=True)
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(vbi.UsageError):
        seed_run.write(tmp_path / "mine", force=True)
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep"


def test_modes_against_the_closed_form():
    m = vbi.modes(vbi.Case.seed(), 4)
    assert len(m) == 4 and list(m.mode) == [1, 2, 3, 4]
    assert m.shapes.shape == (4, len(m.x_m)) == (4, 101)
    # simply supported: f_n = n^2 pi / (2 L^2) sqrt(EI / m)
    f1 = math.pi / (2 * 100.0**2) * math.sqrt(207e9 * 0.174 / 20000.0)
    assert m.closed_form_hz[0] == pytest.approx(f1, rel=1e-12)
    assert np.all(np.abs(m.relative_error) < 1e-6)
    assert np.all(np.diff(m.frequency_hz) > 0)
    assert set(m.table) == {"mode", "frequency_hz", "closed_form_hz", "relative_error"}
    with pytest.raises(vbi.UsageError):
        vbi.modes(vbi.Case.seed(), 0)


def test_validate_returns_the_rows(repo, tmp_path):
    suite = tmp_path / "suite"
    suite.mkdir()
    for name in ["05-two-span.toml", "04-fixed-free.toml"]:
        shutil.copy(repo / "validation" / "suite" / name, suite / name)
    (suite / "09-broken.toml").write_text("[bridge]\nspans = [10.0]\nwrong = 1\n")
    rows = vbi.validate(suite, report=tmp_path / "report.md")
    broken = [r for r in rows if r.failure is not None]
    assert len(broken) == 1 and broken[0].verdict == "ERROR"
    assert "09-broken" in broken[0].case and "[validation]" in broken[0].failure
    assert math.isnan(broken[0].value) and not broken[0].passed
    good = [r for r in rows if r.failure is None]
    assert {r.case for r in good} == {"two-span", "fixed-free"}
    assert all(r.passed and r.verdict == "PASS" and r.error <= r.tolerance for r in good)
    report = (tmp_path / "report.md").read_text()
    assert "two-span" in report and "ERROR" in report


def test_errors_are_exceptions_with_the_clis_message():
    seed = vbi.Case.seed()
    with pytest.raises(vbi.UsageError, match='expected "fe", "fe-modal" or "modal"'):
        vbi.simulate(seed, method="newmark")
    with pytest.raises(vbi.NumericalError, match="non-finite") as e:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", vbi.VbiWarning)
            vbi.simulate(seed.with_(run={"gamma": 0.3, "beta": 0.1}))
    assert isinstance(e.value, ArithmeticError)
    with pytest.raises(vbi.TooLargeError, match="allow_large=True"):
        # the soft limit (without the cut-off's kept acceleration histories, which would pass
        # the machine's memory and be refused outright): 5.15e6 steps, about 5.5 GiB of
        # histories estimated (185 MB measured at 2.6e5 steps, 1.6 times under the estimate);
        # dt = 1e-7 is now refused outright, as it needs more than a 24 GiB machine has
        vbi.simulate(seed.with_(run={"dt": 1e-6, "acceleration_cutoff_hz": "none"}))
    with pytest.raises(vbi.VbiIOError) as e:
        vbi.Case.from_file("/nonexistent/case.toml")
    assert isinstance(e.value, OSError) and e.value.errno == 2
    assert e.value.path == "/nonexistent/case.toml"
    assert str(e.value).startswith("cannot read /nonexistent/case.toml")
    with pytest.raises(vbi.CaseError, match="vehicle"):
        vbi.simulate(seed.with_(vehicle=None))
    with pytest.raises(vbi.UsageError, match="evenly spaced"):
        vbi.sweep(seed, speeds=[60, 70, 85])
    with pytest.raises(vbi.UsageError):
        vbi.sweep(seed, speeds=[60])
    with pytest.raises(TypeError):
        vbi.simulate(42)


def test_errors_name_pythons_keywords_not_the_clis_flags(seed_run, tmp_path):
    """The library names a parameter, Python spells it as its keyword (the CLI's flags are
    checked in tests/cli.rs, the library's names in tests/parameter_names.rs)."""
    seed = vbi.Case.seed()
    for kwargs, expect in [
        ({"modes": 0}, "usage: modes must be at least 1"),
        # the seed: 101 nodes of 2 DOFs less the two pinned deflections, 200 free DOFs
        ({"modes": 500}, "usage: modes=500: the mesh has 200 free DOFs, so at most 200 modes"),
        # the seed span's f1 = 0.2108 Hz
        ({"cutoff_hz": 0.1}, "usage: cutoff_hz=0.1 Hz is below the bridge's first natural"),
        ({"modes": 4, "modal_damping": 1.5}, "usage: modal_damping=1.5: expected a damping"),
    ]:
        with pytest.raises(vbi.UsageError) as e:
            vbi.simulate(seed, method="fe-modal", **kwargs)
        assert str(e.value).startswith(expect), (kwargs, str(e.value))
        assert "--" not in str(e.value) and "`" not in str(e.value), str(e.value)
    with pytest.raises(vbi.UsageError, match='modal_damping=0.02 applies to method="fe-modal" only'):
        vbi.simulate(seed, method="fe", modal_damping=0.02)
    with pytest.raises(vbi.UsageError, match="^usage: count must be at least 1$"):
        vbi.modes(seed, 0)
    seed_run.write(tmp_path / "out")
    with pytest.raises(vbi.UsageError, match="pass force=True to replace it, or choose another dir$"):
        seed_run.write(tmp_path / "out")


def test_a_panic_inside_the_engine_is_an_internal_error_not_a_crash():
    with pytest.raises(vbi.InternalError, match="a bug in vbi"):
        vbi._vbi._panic_for_tests()
    assert vbi.simulate().summary["speed_kmh"] == 72.0  # and the module still works


def test_exceptions_pickle_with_their_attributes():
    try:
        vbi.Case.from_toml("[bridge]\nspans = [10.0]\nwrong = 1\n")
    except vbi.CaseError as e:
        back = pickle.loads(pickle.dumps(e))
        assert (back.file, back.line, back.key, str(back)) == (e.file, e.line, e.key, str(e))


def test_warnings_are_vbi_warnings():
    with pytest.warns(vbi.VbiWarning, match="ignored"):
        vbi.simulate(vbi.Case.seed(), method="fe", modes=3)
    with pytest.warns(vbi.VbiWarning, match="upper end of the range"):
        sw = vbi.sweep(vbi.Case.seed(), speeds=[70, 72, 74])
    assert any("upper end" in w for w in sw.warnings)


def test_modal_method_and_speed_override():
    fe = vbi.simulate(vbi.Case.seed(), speed_kmh=60)
    modal = vbi.simulate(vbi.Case.seed(), method="modal", speed_kmh=60)
    assert fe.speed_kmh == modal.speed_kmh == pytest.approx(60.0, rel=1e-14)
    assert modal.y_maxmax_m == pytest.approx(fe.y_maxmax_m, rel=0.02)


def test_help_shows_parameters_and_units():
    for f in [vbi.simulate, vbi.sweep, vbi.modes, vbi.validate]:
        assert "Parameters" in f.__doc__, f.__name__
    assert "km/h" in vbi.simulate.__doc__ and "km/h" in vbi.sweep.__doc__
    assert "with_" in vbi.Case.__doc__ and vbi.Case.with_.__doc__


def _crossing(case, speed_kmh):
    return vbi.simulate(case, speed_kmh=speed_kmh)


def test_process_pools_run_crossings(tmp_path):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    case = vbi.Case.seed().with_(bridge={"elements_per_span": 40})
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        results = list(pool.map(_crossing, [case, case], [70.0, 80.0]))
    assert [r.speed_kmh for r in results] == pytest.approx([70.0, 80.0])
    assert results[1].summary == vbi.simulate(case, speed_kmh=80.0).summary
    results[0].write(tmp_path / "out")  # the files travelled with the result
    assert (tmp_path / "out" / "history.csv").stat().st_size > 0


def test_speed_grids_from_numpy_mean_their_round_values():
    assert vbi._grid(np.arange(60, 90.1, 0.1)) == (60.0, 90.0, 0.1)
    assert vbi._grid(range(40, 121)) == (40.0, 120.0, 1.0)
    assert vbi._grid([60, 70, 80, 85]) == (60.0, 85.0, 10.0)  # the last interval may be shorter
    assert vbi._grid(None) == (40.0, 120.0, 1.0)
