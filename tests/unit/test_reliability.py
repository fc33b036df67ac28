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
    monkeypatch.setattr(pipeline.checked, "_checker_stamp", lambda: "another version of the checks")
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
    from viscoimpact import files, io, pipeline

    monkeypatch.setattr(files, "_READS", {})  # as at the start of a job (io.script_log)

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


# === issue 25: reliability, second pass ========================================================
# Each test reproduces a row of issue 25 that failed on main at 292ded5.

REPO = Path(__file__).resolve().parents[2]


def _config_with(**sections) -> dict:
    cfg = _shipped_config()
    for sec, values in sections.items():
        cfg[sec] = {**cfg[sec], **values}
    return cfg


# --- a secret in an error message: one guarded reader for every file the config names -------

@pytest.mark.parametrize("key", [("materials", "ed_table"), ("materials", "data_file"),
                                 ("replication", "paper_numbers")])
def test_proc_environ_as_a_config_data_file_is_refused_without_echo(monkeypatch, key):
    from viscoimpact import pipeline

    monkeypatch.setenv("VISCOIMPACT_SECRET_PROBE", "do-not-echo-me")
    cfg = _config_with(**{key[0]: {key[1]: "/proc/self/environ"}})
    with pytest.raises(pipeline.ConfigError) as err:
        pipeline.check_config(cfg, REPO)
    msg = str(err.value)
    assert ".".join(key) in msg and "pseudo-file" in msg, msg
    assert "do-not-echo-me" not in msg and len(msg) < 400, msg


@pytest.mark.parametrize("kind", ["FIFO", "character device"])
@pytest.mark.parametrize("key", [("materials", "ed_table"), ("materials", "data_file"),
                                 ("replication", "paper_numbers")])
def test_fifo_or_dev_zero_as_a_config_data_file_is_named_as_such(tmp_path, kind, key):
    from viscoimpact import pipeline

    if kind == "FIFO":
        p = tmp_path / "fifo"
        os.mkfifo(p)
    else:
        p = Path("/dev/zero")
    cfg = _config_with(**{key[0]: {key[1]: str(p)}})
    with within(5), pytest.raises(pipeline.ConfigError, match=f"{'.'.join(key)}.*{kind}"):
        pipeline.check_config(cfg, REPO)


@pytest.mark.parametrize("key", [("materials", "ed_table"), ("materials", "data_file"),
                                 ("replication", "paper_numbers")])
def test_a_file_of_another_format_is_not_echoed(tmp_path, key):
    # a regular file that is not the expected format (binary, a passwd-like text): named,
    # with no line of it in the message
    from viscoimpact import pipeline

    secret = "root:x:0:0:SECRET_TOKEN=abc123:/root:/bin/bash"
    for data in (f"{secret}\n{secret}\n".encode(), b"\x00\x01\xff\xfe" + secret.encode()):
        p = tmp_path / "other"
        p.write_bytes(data)
        cfg = _config_with(**{key[0]: {key[1]: str(p)}})
        with pytest.raises(pipeline.ConfigError) as err:
            pipeline.check_config(cfg, REPO)
        msg = str(err.value)
        assert str(p) in msg and "SECRET_TOKEN" not in msg and "root:x" not in msg, msg


def test_yaml_errors_give_file_line_and_column_not_a_raw_reader_error(tmp_path):
    from viscoimpact.materials import MaterialsError, load_materials

    p = tmp_path / "m.yaml"
    p.write_text("materials:\n  a: [1, 2\n  SECRET_TOKEN: x\n")
    with pytest.raises(MaterialsError, match=r"m\.yaml:\d+:\d+: not valid YAML") as err:
        load_materials(p)
    assert "SECRET_TOKEN" not in str(err.value)


@pytest.mark.parametrize("name", ["../../../../../../etc/passwd", "/etc/passwd",
                                  "examples/../../../../../../etc/passwd"])
def test_shipped_prefix_cannot_leave_the_data_folder(name):
    from viscoimpact import pipeline
    from viscoimpact.materials import shipped_data

    with pytest.raises(pipeline.ConfigError, match="outside the package's data folder") as err:
        pipeline.data_file(REPO, f"viscoimpact:{name}")
    assert "root:" not in str(err.value)
    cfg = {"measurements": [{"name": "m", "file": f"viscoimpact:{name}"}]}
    with pytest.raises(pipeline.ConfigError, match="outside the package's data folder") as err:
        pipeline.checked_measurements(cfg, REPO, cache=None)
    assert "root:" not in str(err.value)
    with pytest.raises(ValueError, match="outside the package's data folder"):
        shipped_data(name)


def test_cli_shipped_prefix_cannot_leave_the_data_folder(tmp_path, capsys):
    from viscoimpact import cli

    code = cli.main(["invert", "viscoimpact:../../../../../../etc/passwd", "--poisson", "0.5",
                     "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and "outside the package's data folder" in err and "root:" not in err
    assert not (tmp_path / "out").exists()


def test_shipped_prefix_through_a_symlink_out_of_the_folder_is_refused(tmp_path):
    from viscoimpact.files import GuardedFileError, shipped_path

    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "link.csv").symlink_to("/etc/passwd")
    with pytest.raises(GuardedFileError, match="resolves outside"):
        shipped_path(tmp_path / "data", "link.csv")
    assert shipped_path(tmp_path / "data", "examples/a.csv") == tmp_path / "data/examples/a.csv"


# --- inputs taken as numbers that are not: one number parser --------------------------------

NOT_NUMBERS = ["١", "１.５", "1_0", "٠", "١e6", " 1", "1 ", "nan", "inf", "-Infinity", "0x10",
               "1e999", "", "1,5", "+", "e3", "1.5.2", "½", "²"]


@pytest.mark.parametrize("text", NOT_NUMBERS)
def test_parse_number_takes_ascii_decimals_only(text):
    from viscoimpact.checks import parse_number

    with pytest.raises(ValueError, match="^speed must be"):
        parse_number(text, "speed")


@pytest.mark.parametrize("text", ["1", "-0.5", "+2.", ".5", "1.5e-3", "7E+2", "0"])
def test_parse_number_agrees_with_float_on_plain_decimals(text):
    from viscoimpact.checks import parse_number

    assert parse_number(text) == float(text)


@pytest.mark.parametrize("value", [b"1.0", 1.0 + 0j, True], ids=["bytes", "complex", "bool"])
def test_parse_number_takes_text_only(value):
    from viscoimpact.checks import parse_number

    with pytest.raises(ValueError, match="written as text"):
        parse_number(value)


NOT_REALS = {
    "datetime64": np.datetime64("2020-01-01"),
    "arabic-indic digit": "١",
    "fullwidth": "１.５",
    "bytes": b"1.0",
    "bool": True,
    "numpy bool": np.bool_(True),
    "complex128": np.complex128(2 + 3j),
    "bytearray": bytearray(b"1"),
}


@pytest.mark.parametrize("what", NOT_REALS)
@pytest.mark.parametrize("arg", ["g1", "g2"])
def test_solve_impact_refuses_what_is_not_a_real_number(what, arg):
    from viscoimpact import solve_impact

    kwargs = {"g1": 1.0, "g2": 0.5, arg: NOT_REALS[what]}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning on the way
        with pytest.raises(ValueError, match=rf"^{arg} must be a real number"):
            solve_impact(**kwargs)


@pytest.mark.parametrize("fn", ["solve_impact", "impact", "k_of_beta"])
def test_masked_values_are_refused_not_dropped(fn):
    from viscoimpact import solve_impact
    from viscoimpact.scales import impact

    m = np.ma.masked_array([0.5, 0.7], mask=[False, True])
    call = {"solve_impact": lambda: solve_impact(m, 0.5),
            "impact": lambda: impact(1e6, 50.0, 0.005, m, 0.5, rho=7800.0),
            "k_of_beta": lambda: universal.k_of_beta(m)}[fn]
    with pytest.raises(ValueError, match="1 masked value"):
        call()
    # without a masked value it is its data: the same answer as the plain array
    plain = np.ma.masked_array([0.5, 0.7], mask=[False, False])
    np.testing.assert_array_equal(universal.k_of_beta(plain), universal.k_of_beta(plain.data))


@pytest.mark.parametrize("g1", [1.7976931348623157e308, 1e308, 1e300, 1e250])
def test_restitution_never_exceeds_one(g1):
    # the contact force does work >= 0 over the impact: K <= 1 exactly (the rounding of the
    # Taylor sums gave u_e = 1 + 4e-16 at the top of the double range)
    from viscoimpact import solve_impact

    r = solve_impact(g1, 1.0)
    assert float(r.K) <= 1.0 and float(r.u_e) <= 1.0
    with np.errstate(over="ignore"):  # geomspace's own intermediate at the top of the range
        g = np.geomspace(1e300, 1.7976931348623157e308, 64)
    r = solve_impact(g, 1.0)
    assert np.all(r.K <= 1.0)


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    return subprocess.run([sys.executable, "-m", "viscoimpact", *args], capture_output=True,
                          text=True, env=env, timeout=300)


IMPACT = {"--diameter": "0.01", "--density": "7800", "--speed": "1", "--modulus": "1e6",
          "--viscosity": "50", "--poisson": "0.5"}


def _impact_args(**changed: str) -> list[str]:
    opts = {**IMPACT, **{f"--{k}": v for k, v in changed.items()}}
    return ["impact", *[x for kv in opts.items() for x in kv]]


@pytest.mark.slow
@pytest.mark.parametrize(("option", "value"), [
    ("speed", "١"), ("modulus", "١e6"), ("poisson", "٠"), ("speed", "1_0"), ("speed", "１.５"),
    ("diameter", "0.0_1"), ("speed", "1e-300"), ("density", "1e290"), ("modulus", "1e300"),
    ("viscosity", "1e300"), ("diameter", "1e-300"),
])
def test_cli_refuses_non_numbers_and_absurd_values_naming_the_option(option, value):
    out = _cli(*_impact_args(**{option: value}))
    assert out.returncode == 2, out.stdout + out.stderr
    assert f"argument --{option}:" in out.stderr and "Traceback" not in out.stderr
    assert out.stdout == ""


def test_option_types_use_the_one_parser():
    from viscoimpact import cli

    p = cli.build_parser()
    for value in ("١", "1_0", "１.５"):
        with pytest.raises(SystemExit), contextlib.redirect_stderr(open(os.devnull, "w")):
            p.parse_args(_impact_args(speed=value))
    with pytest.raises(SystemExit), contextlib.redirect_stderr(open(os.devnull, "w")):
        p.parse_args(["invert", "x.csv", "--poisson", "0.5", "--out", "o", "--seed", "1_0"])
    args = p.parse_args(_impact_args(speed="1.5e-1"))
    assert args.speed == [0.15]


# --- absurd dimensional values: physical ranges in the API, the CLI and the config ----------

def test_overflowing_scales_are_named_in_user_terms():
    from viscoimpact.scales import impact

    with pytest.raises(ValueError, match=r"floating-point range.*U0 = 1e-300") as err:
        impact(1e6, 50.0, 0.005, 1e-300, 0.5, rho=7800.0)
    assert "g2 must" not in str(err.value)


def _schema_nodes(node, key=()):
    if isinstance(node, dict):
        yield key, node
        for k, v in node.items():
            yield from _schema_nodes(v, (*key, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _schema_nodes(v, (*key, i))


#: the units in a schema description that make a number a dimensional quantity
_UNIT_WORDS = {"(m)": "length", "(m/s)": "speed", "m/s)": "speed", "kg/m^3": "density",
               "(Pa)": "modulus", "(s)": "time", "(m/s^2)": "acceleration"}


def test_every_dimensional_config_key_is_bounded_by_the_physical_ranges():
    import yaml

    from viscoimpact.checks import PHYSICAL_RANGES

    seen = set()
    for path in sorted((REPO / "workflow" / "schemas").glob("*.yaml")):
        schema = yaml.safe_load(path.read_text())
        for key, node in _schema_nodes(schema):
            desc = str(node.get("description", ""))
            kind = node.get("x-quantity")
            unit = next((k for w, k in _UNIT_WORDS.items() if w in desc), None)
            if node.get("type") == "number" and unit and kind is None:
                raise AssertionError(f"{path.name}: {key}: a {unit} without x-quantity")
            items = node.get("items", {}) if node.get("type") == "array" else {}
            if unit and isinstance(items, dict) and items.get("type") == "number":
                assert items.get("x-quantity") == unit, (path.name, key)
            if kind is None:
                continue
            seen.add(kind)
            lo, hi = PHYSICAL_RANGES[kind][:2]
            assert "exclusiveMinimum" not in node, (path.name, key)
            assert lo <= node["minimum"] and node["maximum"] <= hi, (path.name, key)
    assert {"length", "density", "speed", "modulus"} <= seen


def test_config_refuses_a_diameter_of_1e_290_naming_the_key(tmp_path):
    from snakemake.utils import validate

    cfg = _shipped_config()
    cfg["hereditary"]["diameters"] = [1.0e-290, 0.01]
    with pytest.raises(Exception) as err:  # noqa: PT011 - Snakemake's WorkflowError
        validate(cfg, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))
    from viscoimpact import pipeline

    msg = pipeline.config_message(err.value)
    assert msg is not None and msg.startswith("invalid config: hereditary.diameters.0:"), msg
    assert "minimum" in msg, msg


def test_export_fitted_refuses_q_outside_the_unit_interval(tmp_path):
    import xarray as xr

    nc = tmp_path / "spectrum.nc"
    xr.Dataset(attrs={"T_s": 1e-3, "q": 5.0, "C_Pa": 1e5}).to_netcdf(nc, engine="netcdf4")
    from viscoimpact import cli

    out = tmp_path / "out"
    with contextlib.redirect_stderr(open(os.devnull, "w")):
        code = cli.main(["export", "--fitted", str(nc), "--poisson", "0.5", "--diameter",
                         "0.01", "--density", "7800", "--speed-ref", "0.2", "--code", "all",
                         "--out", str(out)])
    assert code == 2
    assert not out.exists() or not any(out.iterdir())


# --- runs that race: inputs hashed before and after, temporary files, --out -----------------

def test_a_rewritten_input_keeps_the_output_out_of_place(tmp_path, monkeypatch):
    # row (a): the restitution job read a CSV that was rewritten meanwhile; its output must
    # not move into place (it would count as up to date: it is newer than the rewrite)
    from viscoimpact import files, io, pipeline
    from viscoimpact.files import InputChangedError

    monkeypatch.setattr(files, "_READS", {})  # as at the start of a job (io.script_log)
    p = csv_file(tmp_path, GOOD_ROWS)
    env: dict = {}
    pipeline.mark_run(env)
    monkeypatch.setenv(pipeline.RUN_ENV, env[pipeline.RUN_ENV])
    read_impacts(p)
    p.write_text(p.read_text().replace("0.016", "0.017"))
    dest = tmp_path / "restitution_fit.csv"
    with pytest.raises(InputChangedError, match=r"m\.csv changed while this job read it"):
        io.write_text("result\n", dest)
    assert not dest.exists() and [q.name for q in tmp_path.iterdir()] == ["m.csv"]
    p.write_text(p.read_text().replace("0.017", "0.016"))  # back to the bytes that were read
    io.write_text("result\n", dest)
    assert dest.read_text() == "result\n"


def test_a_live_writers_temporary_file_is_never_removed(tmp_path):
    # row (c): an orphaned job's clean-up deleted a newer run's temporary file
    from viscoimpact import io

    dest = tmp_path / "br_full.png"
    live = subprocess.Popen(["sleep", "60"])
    dead = subprocess.Popen(["true"])
    dead.wait()
    try:
        theirs = tmp_path / f".br_full.png.vi-{io._tmp_owner(live.pid)}.abc.png.tmp"
        stale = tmp_path / f".br_full.png.vi-{io._tmp_owner(dead.pid)}.abc.png.tmp"
        other_dest = tmp_path / f".br_full.png.pdf.vi-{io._tmp_owner(dead.pid)}.x.tmp"
        for f in (theirs, stale, other_dest):
            f.write_text("partial")
        io.write_text("png\n", dest)
        assert theirs.exists() and not stale.exists() and other_dest.exists()
    finally:
        live.kill()
        live.wait()


_WRITER = ("import sys; sys.path.insert(0, sys.argv[1]); import xarray as xr, numpy as np\n"
           "from viscoimpact.io import write_netcdf\n"
           "ds = xr.Dataset({'x': ('i', np.arange(2000.0))})\n"
           "for _ in range(40): write_netcdf(ds, sys.argv[2])\n")


@pytest.mark.slow
def test_two_writers_of_one_path_at_once_do_not_fail(tmp_path):
    # row (b): two `viscoimpact invert ... --out same` at once crashed with FileNotFoundError
    # on the other's temporary file
    dest = tmp_path / "spectrum.nc"
    procs = [subprocess.Popen([sys.executable, "-c", _WRITER, str(SRC), str(dest)],
                              stderr=subprocess.PIPE, text=True) for _ in range(3)]
    errs = [p.communicate(timeout=300)[1] for p in procs]
    assert [p.returncode for p in procs] == [0, 0, 0], errs
    from viscoimpact.io import read_netcdf

    assert read_netcdf(dest)["x"].size == 2000
    assert [p.name for p in tmp_path.iterdir()] == ["spectrum.nc"]


@pytest.mark.parametrize("out", ["/", "", " ", "/proc", "/etc", "/usr", "/usr/share/x",
                                 "/sys/kernel", "/dev", "/boot"])
def test_out_refuses_root_empty_and_system_folders(out):
    import io as _io

    from viscoimpact import cli

    p = cli.build_parser()
    io_err = _io.StringIO()
    with pytest.raises(SystemExit) as err, contextlib.redirect_stderr(io_err):
        p.parse_args(["invert", "x.csv", "--poisson", "0.5", "--out", out])
    assert err.value.code == 2
    text = io_err.getvalue()
    assert "argument --out:" in text and ("system folder" in text or "empty" in text), text


def test_out_takes_a_folder_of_ones_own(tmp_path):
    from viscoimpact.files import check_output_dir

    assert check_output_dir(tmp_path / "new") == tmp_path / "new"
    assert check_output_dir(".") == Path(".")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="not a directory"):
        check_output_dir(tmp_path / "file")


def test_paths_with_braces_are_given_to_rules_without_them(tmp_path, monkeypatch):
    # row (e): a clone inside a folder named x{name}: every absolute path had a "wildcard"
    from viscoimpact import pipeline

    clone = tmp_path / "x{name}" / "clone"
    (clone / "src").mkdir(parents=True)
    monkeypatch.chdir(clone)
    assert pipeline.rule_path(clone / "src" / "a.py") == "src/a.py"
    assert pipeline.rule_path("/plain/path.py") == "/plain/path.py"
    monkeypatch.chdir(tmp_path)
    with pytest.raises(pipeline.ConfigError, match="braces"):
        pipeline.rule_path(clone / "src" / "a.py")


# --- smaller rows ---------------------------------------------------------------------------

def test_a_duplicate_row_written_another_way_is_warned(tmp_path):
    rows = [*GOOD_ROWS, GOOD_ROWS[0].replace("0.016", "1.6e-2")]
    assert rows[-1] != GOOD_ROWS[0]
    with pytest.warns(MeasurementsWarning, match="repeat an earlier row"):
        imp = read_impacts(csv_file(tmp_path, rows))
    assert imp.duplicates == ((len(rows) + 1, 2),)


def test_models_compute_reads_only_its_keys():
    # models.laws_* (the contact-law rules' keys) must not rerun models_compute: its params
    # hold only what workflow/scripts/models_compute.py reads
    import re

    script = (REPO / "workflow" / "scripts" / "models_compute.py").read_text()
    read_keys = set(re.findall(r'cfg\["(\w+)"\]', script))
    rules = (REPO / "workflow" / "rules" / "models.smk").read_text()
    block = rules[rules.index("rule models_compute:"):rules.index("rule models_plot:")]
    assert 'models=config_keys("models", MODELS_COMPUTE_KEYS)' in block, block
    m = re.search(r'^MODELS_COMPUTE_KEYS = \(([^)]*)\)', rules, flags=re.M)
    assert m is not None, rules
    given = set(re.findall(r'"(\w+)"', m.group(1)))
    assert given == read_keys and not any(k.startswith("laws_") for k in given)


def test_read_only_numba_cache_dir_is_warned_with_its_cost(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    code = ("import warnings; warnings.simplefilter('always'); "
            "from viscoimpact import _numba_cache as c; c.configure()")
    env = {**os.environ, "PYTHONPATH": str(SRC), "NUMBA_CACHE_DIR": str(ro)}
    if os.geteuid() == 0:  # root writes anyway: a file where the folder should be
        ro.chmod(0o700)
        ro.rmdir()
        ro.write_text("not a folder")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "not writable" in out.stderr and "every process compiles" in out.stderr
    assert "3 s" in out.stderr


# --- issue 21 item 8: the Snakemake patch is pinned -------------------------------------------

def test_snakemake_is_the_pinned_release_of_the_lock_patch():
    # protect_other_runs_locks replaces a private method of Snakemake 9.27.1; on any other
    # release (or if the method's source changed) this fails loudly: review the patch
    # (docs/reliability.md, "The Snakemake lock patch") and update SNAKEMAKE_PINNED
    import snakemake

    from viscoimpact.pipeline import locks

    version, digest = locks._delete_locks_source()
    assert snakemake.__version__ == locks.SNAKEMAKE_PINNED, (
        f"Snakemake {snakemake.__version__} installed, the lock patch is for "
        f"{locks.SNAKEMAKE_PINNED}: check whether upstream fixed _delete_locks")
    assert digest == locks.DELETE_LOCKS_SHA256, "FilePersistence._delete_locks changed upstream"
    pinned = [ln for ln in (REPO / "requirements.lock").read_text().splitlines()
              if ln.startswith("snakemake==")]
    assert pinned == [f"snakemake=={locks.SNAKEMAKE_PINNED}"]


def test_lock_patch_stays_off_on_another_snakemake(monkeypatch):
    from snakemake.persistence.file import FilePersistence

    from viscoimpact.pipeline import locks

    before = FilePersistence._delete_locks
    if getattr(before, "_viscoimpact", False):
        monkeypatch.setattr(FilePersistence, "_delete_locks", before._viscoimpact_original)
    monkeypatch.setattr(locks, "SNAKEMAKE_PINNED", "0.0.0")
    with pytest.warns(RuntimeWarning, match="not the pinned 0.0.0"):
        assert locks.protect_other_runs_locks() is False
    assert not getattr(FilePersistence._delete_locks, "_viscoimpact", False)


def test_pipeline_names_stay_importable_from_the_package():
    # issue 21 item 8: the split keeps every name of the old module
    from viscoimpact import pipeline

    for name in ("ConfigError", "pkg_deps", "module_path", "package_dir", "check_config",
                 "check_config_file", "check_config_size", "config_message", "config_subset",
                 "fill_config_defaults", "check_finite", "schema_dir", "data_file_keys",
                 "SHIPPED", "shipped_data_dir", "data_file", "missing_data_file", "data_path",
                 "check_data_files", "check_grid", "check_materials_config",
                 "check_fig3_speeds", "check_bench_config", "measurement_defaults",
                 "CHECKED_CACHE", "checked_measurements", "approx7_sizes", "RUN_FLOCK",
                 "clear_stale_locks", "RUN_ENV", "mark_run", "protect_other_runs_locks",
                 "MAX_CONFIG_BYTES", "MAX_CONFIG_ALIASES", "MAX_CONFIG_NODES"):
        assert hasattr(pipeline, name), name


@pytest.mark.parametrize("value", ["0.01", b"0.01", True, np.datetime64("2020-01-01"),
                                   0.01 + 0j], ids=["str", "bytes", "bool", "datetime", "complex"])
def test_hereditary_arguments_go_through_the_one_validator(value):
    # issue 21 item 6: hereditary_fast's argument check is checks.bounded (np.asarray(v,
    # dtype=float) took the string '0.01' and the bool True as numbers)
    from viscoimpact.hereditary_fast import _check_positive

    with pytest.raises(ValueError, match="^R must be a real number"):
        _check_positive("R", value)
    assert _check_positive("R", [0.01, 0.02]).tolist() == [0.01, 0.02]


@pytest.mark.parametrize("value", ["0.005", True, np.datetime64("2020-01-01"), 0.005 + 0j,
                                   float("nan"), -0.005],
                         ids=["str", "bool", "datetime", "complex", "nan", "negative"])
def test_ladder_scalars_go_through_the_one_validator(value):
    from viscoimpact.ladder import _check_scalar

    with pytest.raises(ValueError, match="^R must be"):
        _check_scalar("R", value)
    assert _check_scalar("R", np.float32(0.25)) == 0.25
