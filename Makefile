# sphsim: every target installs what it needs first, so on a fresh machine `make demo` and
# `make test` are the only commands a newcomer types.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install test demo validate bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/pytest -q -m "not slow" tests

demo: $(STAMP)
	mkdir -p out
	$(BIN)/sphsim run cases/dam_break.yaml --set solver.dx=0.04 --set output.path=out/dam_break_demo.nc --overwrite
	$(BIN)/sphsim postprocess out/dam_break_demo.nc --out out/dam_break_demo_post
	@echo "result: out/dam_break_demo.nc; front comparison: out/dam_break_demo_post/front.csv and front_vs_martin_moyce.png"

validate: $(STAMP)
	$(BIN)/python scripts/validate.py
	$(BIN)/python scripts/isph_vs_wcsph.py --dx 0.02
	$(BIN)/python scripts/stability.py --size full
	$(BIN)/python scripts/speed_vs_error.py
	$(BIN)/python scripts/cfl_study.py --dx 0.04 0.02 --set domain.height=4.0
	$(BIN)/python scripts/scaling.py

bench: $(STAMP)
	$(BIN)/sphsim bench --steps 2000 --threads 1,2

clean:
	rm -rf out .pytest_cache
