# viscoimpact: `make results` regenerates the paper's results, `make test` runs the tests.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
CORES   ?= all

.PHONY: results report test test-unit test-faults test-release test-all test-slurm lint clean \
	venv bench browser

venv: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	$(BIN)/viscoimpact compile
	touch $(STAMP)

results: $(STAMP)
	$(BIN)/snakemake --cores $(CORES)

# report_targets: the results of `rule all`, and those of other targets (bench) that exist,
# brought up to date first, so that the report shows no stale file
report: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) report_targets
	$(BIN)/snakemake --report results/report.html report_targets
	$(BIN)/python -m viscoimpact.reportpage results/report.html results/index.html

# speed against accuracy: work-precision chart, speed ratios, stability map (results/bench/);
# not part of `make results`; takes the whole machine for the timing job (~10 min)
bench: $(STAMP)
	$(BIN)/python -m pip install --quiet heyoka==7.13.2 || echo "heyoka not installed: its rows are skipped"
	$(BIN)/python -m pip install --quiet numbalsoda==0.3.4 || echo "numbalsoda not installed (it needs gfortran): its rows are skipped"
	$(BIN)/snakemake --cores $(CORES) bench

# the test command (< 10 min here): ruff, every unit test and the pipeline runs of
# tests/integration but those of test-faults and test-release; CI (.ci/run) runs all three
test: $(STAMP)
	$(BIN)/ruff check src tests workflow
	$(BIN)/python -m pytest -m "not faults and not release" --durations=15

# runs killed, interrupted or starved on purpose (issue 16): kill -9 mid-write, orphaned jobs,
# two runs' locks, a read-only package and HOME
test-faults: $(STAMP)
	$(BIN)/python -m pytest -m faults

# the package and workflow as shipped: the installed wheel, reuse as a Snakemake module, the
# report after `snakemake bench` and in a real browser, byte-identical reruns
test-release: $(STAMP)
	$(BIN)/python -m pytest -m release

# the browser of the report's release test (tests/integration/test_report_page.py): Debian's
# Chromium and the playwright client (no browser download: it drives /usr/bin/chromium); run
# by .ci/run before test-release; without it that test skips and says why
browser: $(STAMP)
	command -v chromium >/dev/null || (apt-get update -qq && apt-get install -y -qq chromium)
	$(BIN)/python -m pip install --quiet playwright==1.65.2

# all of the above in one pytest session
test-all: $(STAMP)
	$(BIN)/ruff check src tests workflow
	$(BIN)/python -m pytest

# the inner loop (< 1 min): ruff and the unit tests without those marked slow, on every core
test-unit: $(STAMP)
	$(BIN)/ruff check src tests workflow
	$(BIN)/python -m pytest tests/unit -m "not slow" -q -n auto

# the pipeline on a one-node Slurm cluster brought up on this machine (root: installs slurm-wlm
# and munge if missing), against a local run; not part of `make test`
test-slurm: $(STAMP)
	VISCOIMPACT_TEST_SLURM=1 $(BIN)/python -m pytest -v -rP tests/integration/test_slurm.py

lint: $(STAMP)
	$(BIN)/ruff check src tests workflow

clean:
	rm -rf results logs .snakemake
