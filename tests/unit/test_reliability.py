"""Issue 16 (reliability): extreme, hostile or unlucky input gives a clear error, never a hang
or silent garbage.  Each test names the row of the issue it reproduces."""

from __future__ import annotations

import contextlib
import hashlib
import os
import signal
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from measurement_cases import GOOD_ROWS, HEADER

from viscoimpact import universal
from viscoimpact.asymptotics import COEFF_3460
from viscoimpact.measurements import read
from viscoimpact.measurements.entries import check_entries
from viscoimpact.measurements.read import (
    MAX_BYTES,
    MAX_ROWS,
    MeasurementsError,
    MeasurementsWarning,
    read_impacts,
)

SRC = Path(__file__).resolve().parents[2] / "src"


@contextlib.contextmanager
def within(seconds: int):
    """Fail (instead of hanging the suite) if the block runs longer than ``seconds``."""
    def alarm(signum, frame):
        raise TimeoutError(f"still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def csv_file(tmp_path: Path, rows: list[str], header: str = HEADER, name="m.csv") -> Path:
    p = tmp_path / name
    p.write_text(header + "\n" + "\n".join(rows) + "\n")
    return p


def replaced(row: int, col: int, value: str) -> list[str]:
    rows = [r.split(",") for r in GOOD_ROWS]
    rows[row][col] = value
    return [",".join(r) for r in rows]


# --- row 5: K within rounding of 1 -----------------------------------------------------------

@pytest.mark.parametrize("inverse", [universal.s_of_k])
@pytest.mark.parametrize("k", [0.9999999999999999, 1 - 4.4e-16, 1 - 1e-13])
def test_k_next_to_one_raises_within_a_second(inverse, k):
    universal.k_of_s(1.0)  # the interpolant, built once, is not what is timed
    with within(2), pytest.raises(ValueError, match="within 1e-12 of 1.*K = 1"):
        inverse(k)


@pytest.mark.parametrize("inverse", [universal.s_of_k])
def test_k_just_resolved_follows_the_hertz_slope(inverse):
    # 1 - K = 3.4603 s + O(s^2) as s -> 0 (asymptotics.k_small_s): at 1 - K = 1e-11 the
    # solver's absolute error in K (~4e-16) leaves s accurate to ~1e-4
    k = 1.0 - 1e-11
    with within(5):
        s = float(inverse(k))
    assert s == pytest.approx(1e-11 / COEFF_3460, rel=2e-4)


def test_k_next_to_one_refused_at_parse_time(tmp_path):
    p = csv_file(tmp_path, replaced(1, 4, "0.9999999999999999"))
    with pytest.raises(MeasurementsError, match=r"m\.csv:3: column 'K': K is within 1e-12"):
        read_impacts(p)


# --- row 6: solve_impact(1e308, 1) hangs in the compiled kernel -----------------------------

@pytest.mark.slow
@pytest.mark.parametrize("args", ["1e308, 1.0", "[1.0, 1e308], [1.0, 1.0]"])
def test_huge_g1_is_solved_instead_of_hanging(args):
    """Within a second (after the compile, timed apart), and right: g1 = 1e308 is all but
    elastic, tau_i g1^(2/5) = tau_i(1, 0) of Hertz (closed form) and K = 1."""
    code = ("import time, numpy as np\nfrom viscoimpact import solve_impact\n"
            "from viscoimpact.scales import HERTZ_TAU_I\nsolve_impact(1.0, 1.0)\n"
            f"t = time.perf_counter()\nr = solve_impact({args})\n"
            "dt = time.perf_counter() - t\ng1 = np.atleast_1d(r.g1)\n"
            "i = int(np.argmax(g1))\n"
            "print(dt, float(np.atleast_1d(r.K)[i]), "
            "float(np.atleast_1d(r.tau_i)[i] * g1[i] ** 0.4 / HERTZ_TAU_I))\n")
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             timeout=600, env=env)
    except subprocess.TimeoutExpired:
        pytest.fail("solve_impact did not return")
    dt, K, ratio = map(float, out.stdout.split())
    assert dt < 1.0, out.stdout
    assert K == pytest.approx(1.0, abs=1e-12) and ratio == pytest.approx(1.0, rel=1e-12)


# --- rows 9, 10: every column's physical range at parse time ---------------------------------

@pytest.mark.parametrize(("col", "value"), [
    (0, "1e-300"), (0, "1e300"), (1, "1e300"), (1, "1e-300"), (2, "1e300"), (2, "1e-300"),
    (3, "1e300"), (3, "1e-300"), (4, "1e-300"),
])
def test_out_of_physical_range_is_named_at_parse_time(tmp_path, col, value):
    name = HEADER.split(",")[col]
    p = csv_file(tmp_path, replaced(2, col, value))
    with pytest.raises(MeasurementsError, match=rf"m\.csv:4: column '{name}': "):
        read_impacts(p)


def test_the_physical_ranges_give_finite_results_at_their_corners():
    # the extreme corners of PHYSICAL_RANGE through the forward formulas stay finite and > 0
    from viscoimpact.scales import mass_speed_variable, sphere_mass

    lo = {c: r[0] for c, r in read.PHYSICAL_RANGE.items()}
    hi = {c: r[1] for c, r in read.PHYSICAL_RANGE.items()}
    for d in (lo, hi):
        for rho in (lo, hi):
            for u in (lo, hi):
                R = 0.5 * d["ball_diameter_m"]
                M = sphere_mass(R, rho["ball_density_kg_m3"])
                X = mass_speed_variable(M, R, u["speed_m_s"])
                for t in (lo["contact_time_s"], hi["contact_time_s"]):
                    for tau in (universal.tau_i_of_s(1e24), universal.tau_i_of_s(0.0)):
                        G = (X * tau / t) ** 2.5
                        assert np.isfinite(G) and G > 0


# --- row 12: duplicates, ASCII numerals only --------------------------------------------------

def test_duplicate_rows_are_warned_about(tmp_path):
    rows = GOOD_ROWS + [GOOD_ROWS[1], GOOD_ROWS[1], GOOD_ROWS[3]]
    p = csv_file(tmp_path, rows)
    with pytest.warns(MeasurementsWarning, match=r"3 of 7 data rows repeat.*lines 6 \(= line 3\)"):
        imp = read_impacts(p)
    assert imp.duplicates == ((6, 3), (7, 3), (8, 5))


def test_distinct_rows_give_no_warning(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_impacts(csv_file(tmp_path, GOOD_ROWS))


@pytest.mark.parametrize("cell", ["0.01_6", "٠.٠١٦", "０.０１６", "0x10", "1e", ".", "0,016"])
def test_only_ascii_decimal_numbers(tmp_path, cell):
    rows = [r.replace("0.016", cell) for r in GOOD_ROWS] if "," not in cell else None
    if rows is None:
        rows = [GOOD_ROWS[0].replace("0.016", '"0,016"'), *GOOD_ROWS[1:]]
    with pytest.raises(MeasurementsError, match=r"m\.csv:2: column 'K': not a number"):
        read_impacts(csv_file(tmp_path, rows))


def test_speed_cell_with_digit_separator(tmp_path):
    # the example: 78_00 in a numeric column
    with pytest.raises(MeasurementsError, match=r"m\.csv:2: column 'ball_density_kg_m3'"):
        read_impacts(csv_file(tmp_path, replaced(0, 1, "78_00")))


# --- row 13: non-real arrays at the public API ------------------------------------------------

BAD_ARRAYS = {
    "complex": np.array([0.5 + 0.1j]),
    "complex scalar": 0.5 + 0j,
    "datetime64": np.array(["2024-01-01"], dtype="datetime64[D]"),
    "timedelta64": np.array([3], dtype="timedelta64[s]"),
    "huge int": 10**400,
    "string": "0.5",
    "bool": np.array([True]),
    "object": np.array([object()]),
}


@pytest.mark.parametrize("what", BAD_ARRAYS)
@pytest.mark.parametrize(("fn", "arg"), [
    (universal.k_of_s, "s"), (universal.tau_i_of_s, "s"), (universal.s_of_beta, "beta"),
    (universal.k_of_beta, "beta"), (universal.s_of_k, "K"),
    (universal.s_of_beta_exact, "beta"), (universal.k_of_beta_exact, "beta"),
    (lambda x: universal.k_to_tolerance(x, 1e-3), "beta"),
])
def test_universal_refuses_non_real_arrays(fn, arg, what):
    with pytest.raises(ValueError, match=rf"^{arg} must be a real number"):
        fn(BAD_ARRAYS[what])


def test_huge_int_message_says_why():
    with pytest.raises(ValueError, match="too large for a float"):
        universal.k_of_s(10**400)


def test_real_input_of_every_kind_still_works():
    # Python int, NumPy int and float32 give the float64 answer
    ref = universal.k_of_s(np.array([2.0]))
    for x in ([2], np.array([2], dtype=np.int32), np.array([2.0], dtype=np.float32)):
        np.testing.assert_array_equal(universal.k_of_s(x), ref)


# --- row 16: non-regular files, no echo of a file's content -----------------------------------

def test_proc_file_is_refused_without_echo(tmp_path, monkeypatch):
    monkeypatch.setenv("VISCOIMPACT_SECRET_PROBE", "do-not-echo-me")
    with pytest.raises(MeasurementsError) as err:
        read_impacts("/proc/self/environ")
    assert "pseudo-file" in str(err.value) and "do-not-echo-me" not in str(err.value)


@pytest.mark.parametrize("kind", ["directory", "FIFO", "character device"])
def test_non_regular_files_are_named_as_such(tmp_path, kind):
    if kind == "directory":
        p = tmp_path
    elif kind == "FIFO":
        p = tmp_path / "fifo"
        os.mkfifo(p)
    else:
        p = Path("/dev/zero")
    with within(5), pytest.raises(MeasurementsError, match=f"{kind}.*not a regular file"):
        read_impacts(p)


def test_errors_quote_only_an_excerpt(tmp_path):
    secret = "x" * 5000
    bad_header = tmp_path / "h.csv"
    bad_header.write_text(secret + "," + HEADER + "\n" + "\n".join(GOOD_ROWS))
    bad_cell = csv_file(tmp_path, replaced(0, 0, "1" * 3000 + "z"))
    for p in (bad_header, bad_cell):
        with pytest.raises(MeasurementsError) as err:
            read_impacts(p)
        assert len(str(err.value)) < 400, str(err.value)[:200]


# --- row 8: size and row limits, no re-parse of an unchanged file ------------------------------

def test_file_above_the_size_limit_is_refused_before_reading(tmp_path):
    p = tmp_path / "big.csv"
    with open(p, "wb") as fh:  # sparse: the test writes no data
        fh.truncate(MAX_BYTES + 1)
    with within(2), pytest.raises(MeasurementsError, match=f"above the limit of {MAX_BYTES}"):
        read_impacts(p)


def test_file_above_the_row_limit_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(read, "MAX_ROWS", 10)
    p = csv_file(tmp_path, [GOOD_ROWS[i % 4].replace(",0.3,", f",0.{i + 1},")
                            for i in range(11)])
    with pytest.raises(MeasurementsError, match=r"m\.csv:12: more than 10 data rows"):
        read_impacts(p)
    assert MAX_ROWS == 100_000  # the documented limit (docs/own-data.md)


def test_unchanged_file_is_not_parsed_again(tmp_path, monkeypatch):
    p = csv_file(tmp_path, GOOD_ROWS + [GOOD_ROWS[0]])
    calls = []
    real = read.parse_impacts
    monkeypatch.setattr(read, "parse_impacts", lambda *a: calls.append(a) or real(*a))
    entries = [{"name": "m", "file": str(p)}]
    good: dict = {}
    for _ in range(3):
        with pytest.warns(MeasurementsWarning, match="repeat an earlier row"):
            check_entries(entries, known_good=good)
    assert len(calls) == 1  # the duplicate warning is repeated from the cache
    p.write_text(p.read_text().replace("0.016", "0.9999999999999999"))
    with pytest.raises(MeasurementsError, match="within 1e-12"):
        check_entries(entries, known_good=good)


def test_pipeline_cache_survives_a_restart_and_the_checker_version(tmp_path, monkeypatch):
    from viscoimpact import pipeline

    repo = Path(__file__).resolve().parents[2]
    p = csv_file(tmp_path, GOOD_ROWS)
    cache = tmp_path / "cache.json"
    cfg = {"measurements": [{"name": "m", "file": str(p)}]}
    calls = []
    real = read.parse_impacts
    monkeypatch.setattr(read, "parse_impacts", lambda *a: calls.append(a) or real(*a))
    pipeline.checked_measurements(cfg, repo, cache=cache)
    pipeline.checked_measurements(cfg, repo, cache=cache)
    assert len(calls) == 1 and cache.is_file()
    monkeypatch.setattr(pipeline, "_checker_stamp", lambda: "another version of the checks")
    pipeline.checked_measurements(cfg, repo, cache=cache)
    assert len(calls) == 2


# --- row 4: braces in a file path -------------------------------------------------------------

def test_braces_in_a_file_path_are_refused(tmp_path):
    p = csv_file(tmp_path, GOOD_ROWS, name="{name}.csv")
    csv_file(tmp_path, ["garbage"], name="m.csv")
    with pytest.raises(MeasurementsError, match=r"measurements\[0\]\.file: braces"):
        check_entries([{"name": "m", "file": str(p)}])


# --- row 3: the hash recorded is that of the bytes parsed -------------------------------------

def test_hash_is_of_the_parsed_bytes(tmp_path):
    p = csv_file(tmp_path, GOOD_ROWS)
    data = p.read_bytes()
    imp = read.parse_impacts(p, data)
    p.write_text("rewritten\n")  # after the read: the recorded hash is the parsed content's
    assert imp.sha256 == hashlib.sha256(data).hexdigest()


# --- row 11: config keys whose range the code needs -------------------------------------------

def _shipped_config():
    import yaml

    return yaml.safe_load((Path(__file__).resolve().parents[2] / "config" / "config.yaml")
                          .read_text())


def test_fig3_u0_min_below_the_solver_range_is_named():
    from viscoimpact import pipeline

    cfg = _shipped_config()
    cfg["fig3"]["u0_min"] = 1.0e-100
    with pytest.raises(pipeline.ConfigError, match=r"fig3\.u0_min: must be >= .* got 1e-100"):
        pipeline.check_config(cfg, Path(__file__).resolve().parents[2])


@pytest.mark.slow
def test_fig3_min_speed_is_where_the_figure_starts_failing():
    # the bound against fig3_dataset itself: just inside it computes, just outside it fails
    from viscoimpact.materials import load_materials, read_ed_csv
    from viscoimpact.pipeline import data_path
    from viscoimpact.replication.fig3 import fig3_dataset, min_speed

    repo = Path(__file__).resolve().parents[2]
    cfg = _shipped_config()
    data = load_materials(data_path(cfg, repo, "materials", "data_file"))
    table = read_ed_csv(data_path(cfg, repo, "materials", "ed_table"))
    nu, tol = cfg["materials"]["poisson_ratio_glassy"], cfg["fig3"]["tolerance"]
    lo = min_speed(data, table, nu)
    fig3_dataset(data, table, nu, np.array([lo * 1.01, 1.0]), tol)
    with pytest.raises(ValueError, match="beta must lie"):
        fig3_dataset(data, table, nu, np.array([lo / 1.5, 1.0]), tol)


# --- rows 14, 15: a corrupt intermediate result, a full disk ----------------------------------

def _dataset(n=1000):
    import xarray as xr

    return xr.Dataset({"x": ("i", np.arange(float(n)), {"long_name": "x", "units": "1"})})


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty"])
def test_corrupt_netcdf_is_named_with_the_way_to_rebuild_it(tmp_path, damage):
    from viscoimpact.io import CorruptResultError, read_netcdf, write_netcdf

    p = write_netcdf(_dataset(), tmp_path / "k_beta.nc")
    data = p.read_bytes()
    p.write_bytes({"truncate": data[: len(data) // 2], "garbage": b"\x89HDF" + b"x" * 100,
                   "empty": b""}[damage])
    with pytest.raises(CorruptResultError, match=r"k_beta\.nc is not a readable NetCDF.*"
                       r"rebuild it: `snakemake --forcerun .*k_beta\.nc`"):
        read_netcdf(p)
    with pytest.raises(FileNotFoundError):
        read_netcdf(tmp_path / "missing.nc")


@pytest.fixture
def tiny_fs(tmp_path):
    """A 64 KiB tmpfs (root only), unmounted afterwards."""
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    if os.geteuid() != 0 or subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)],
            capture_output=True).returncode != 0:
        pytest.skip("needs root and mount (a tmpfs of 64 KiB)")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", str(mnt)], check=False)


def test_full_disk_says_so_and_leaves_nothing(tiny_fs):
    from viscoimpact.io import write_csv, write_netcdf

    with pytest.raises(OSError, match="No space left on device") as err:
        write_netcdf(_dataset(100_000), tiny_fs / "big.nc")
    assert "big.nc" in str(err.value)
    import pandas as pd

    with pytest.raises(OSError, match="No space left on device"):
        write_csv(pd.DataFrame({"x": np.arange(100_000.0)}), tiny_fs / "big.csv")
    assert list(tiny_fs.iterdir()) == []


# --- rows 7, 17, 19: config files bounded, plain, messages naming the real cause --------------

LAUGHS = "\n".join(["a0: &a0 [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"] + [
    f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 7)]) + "\n"


def test_billion_laughs_is_stopped_within_the_node_budget():
    import yaml

    from viscoimpact import pipeline

    cfg = yaml.safe_load(LAUGHS)  # 10^7 leaves, shared: cheap to load, not to walk
    with within(2), pytest.raises(pipeline.ConfigError, match="more than 100000 values"):
        pipeline.check_config_size(cfg)
    pipeline.check_config_size(_shipped_config())


def test_config_file_aliases_are_bounded(tmp_path):
    from viscoimpact import pipeline

    p = tmp_path / "c.yaml"
    p.write_text("a: &a 1\nb: [" + ", ".join(["*a"] * 101) + "]\n")
    with pytest.raises(pipeline.ConfigError, match=r"c\.yaml:2: more than 100 YAML aliases"):
        pipeline.check_config_file(p)
    p.write_text("x" * (pipeline.MAX_CONFIG_BYTES + 1))
    with pytest.raises(pipeline.ConfigError, match="above the limit"):
        pipeline.check_config_file(p)


@pytest.mark.parametrize(("text", "match"), [
    ("fig2:\n  n_beta: !!python/object/apply:os.getcwd []\n",
     r":2: the YAML tag 'tag:yaml.org,2002:python/object/apply:os.getcwd' is not allowed"),
    ("fig2: !custom {}\n", r":1: the YAML tag '!custom' is not allowed"),
    ("__use_yte__: true\nfig2: {}\n", r":1: __use_yte__ is refused"),
    ("fig2:\n\tn_beta: 5\n", r":2:1: not valid YAML"),
])
def test_config_file_that_is_not_plain_yaml_is_named(tmp_path, text, match):
    from viscoimpact import pipeline

    p = tmp_path / "c.yaml"
    p.write_text(text)
    with pytest.raises(pipeline.ConfigError, match=match):
        pipeline.check_config_file(p)
    pipeline.check_config_file(Path(__file__).resolve().parents[2] / "config" / "config.yaml")


def _schema_error(instance, expected):
    import jsonschema
    from snakemake.exceptions import WorkflowError

    try:
        jsonschema.validate({"fig2": {"k": instance}}, {"properties": {"fig2": {
            "properties": {"k": {"type": expected}}}}})
    except jsonschema.ValidationError:
        try:
            raise WorkflowError("validation failed")
        except WorkflowError as err:
            return err


def test_string_hint_names_the_real_cause():
    from viscoimpact import pipeline

    # --config 'fig2={n_beta: 5}': Snakemake's parser gives nested values as strings
    msg = pipeline.config_message(_schema_error("5", "integer"))
    assert "--config" in msg and "decimal point" not in msg
    # 1e-4 without a point: YAML 1.1 reads it as a string
    msg = pipeline.config_message(_schema_error("1e-4", "number"))
    assert "decimal point" in msg


# --- rows 1, 2: orphaned jobs, the run lock protects every run's locks ------------------------

_HOLD = ("import sys, time; sys.path.insert(0, sys.argv[2]); from viscoimpact import pipeline "
         "as pl; print(pl.clear_stale_locks(sys.argv[1]), flush=True); time.sleep(60)")
_ONCE = ("import sys; sys.path.insert(0, sys.argv[2]); from viscoimpact import pipeline as pl; "
         "print(pl.clear_stale_locks(sys.argv[1]))")


def _start_run(workdir: Path) -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen([sys.executable, "-c", _HOLD, str(workdir), str(SRC)],
                            stdout=subprocess.PIPE, text=True)
    return proc, proc.stdout.readline().strip()


def test_second_runs_locks_survive_the_first_runs_exit(tmp_path):
    locks = tmp_path / ".snakemake" / "locks"
    a, first = _start_run(tmp_path)  # run A: finds no other run
    try:
        b, second = _start_run(tmp_path)  # run B, started during A, writes its lock
        try:
            locks.mkdir(parents=True, exist_ok=True)
            (locks / "1.output.lock").write_text("results/measurements/m/spectrum.nc\n")
            a.kill()
            a.wait()
            # run C, started once A has exited and while B lives: B's lock must stay
            c = subprocess.run([sys.executable, "-c", _ONCE, str(tmp_path), str(SRC)],
                               capture_output=True, text=True, timeout=60)
            assert c.stdout.strip() == "False", c.stderr
            assert (locks / "1.output.lock").exists()
        finally:
            b.kill()
            b.wait()
    finally:
        a.kill()
        a.wait()
    assert (first, second) == ("False", "False")  # nothing stale to clear at their starts
    # once every run is gone, the lock files left behind are stale: the next run clears them
    c = subprocess.run([sys.executable, "-c", _ONCE, str(tmp_path), str(SRC)],
                       capture_output=True, text=True, timeout=60)
    assert c.stdout.strip() == "True" and not locks.exists()


def test_snakemake_removes_only_its_own_lock_files(tmp_path):
    from snakemake.persistence.file import FilePersistence

    from viscoimpact import pipeline

    assert pipeline.protect_other_runs_locks()
    lockdir = tmp_path / "locks"
    lockdir.mkdir()
    for name in ("0.input.lock", "0.output.lock", "1.output.lock"):
        (lockdir / name).write_text("x")

    class Run:  # the state FilePersistence._delete_locks works on
        _lockdir = str(lockdir)
        _lockfile = {"input": str(lockdir / "0.input.lock"),
                     "output": str(lockdir / "0.output.lock")}

    FilePersistence._delete_locks(Run())
    assert sorted(p.name for p in lockdir.iterdir()) == ["1.output.lock"]
    Run._lockfile = {"output": str(lockdir / "1.output.lock")}
    FilePersistence._delete_locks(Run())
    assert not lockdir.exists()  # the last run out removes the directory


def test_an_orphaned_job_does_not_move_its_output_into_place(tmp_path, monkeypatch):
    from viscoimpact import io, pipeline

    dest = tmp_path / "k_beta.csv"
    dest.write_text("newer result of the rerun\n")
    run = subprocess.Popen(["sleep", "60"])
    env: dict = {}
    identity = io.run_identity(run.pid)
    run.kill()
    run.wait()
    monkeypatch.setenv(pipeline.RUN_ENV, identity)
    with pytest.raises(io.OrphanedJobError, match=f"pid {run.pid}.* has ended"):
        with io.atomic_path(dest) as tmp:
            tmp.write_text("stale result of the killed run\n")
    assert dest.read_text() == "newer result of the rerun\n"
    assert list(tmp_path.iterdir()) == [dest]
    # a job of a live run (this process) writes as usual
    pipeline.mark_run(env)
    monkeypatch.setenv(pipeline.RUN_ENV, env[pipeline.RUN_ENV])
    io.write_text("from a live run\n", dest)
    assert dest.read_text() == "from a live run\n"
