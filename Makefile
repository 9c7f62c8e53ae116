# Set-up is part of every target: a fresh clone needs only `make demo` or `make test`.
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# The Kaitai Struct compiler (npm) that the Kaitai export tests run.
KSC    := tools/kaitai/node_modules/.installed

.PHONY: demo test examples pictures bench fuzz mutate clean

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q -e '.[test,peers]'
	touch $(STAMP)

$(KSC): tools/kaitai/package-lock.json
	npm ci --prefix tools/kaitai --no-audit --no-fund
	touch $(KSC)

# check exits 1 on the planted deviations of examples/broken.rtm: that is the demo
demo: $(STAMP)
	$(VENV)/bin/rtmschema info examples/*.rtm
	$(VENV)/bin/rtmschema check examples/ || test $$? -eq 1

test: $(STAMP) $(KSC)
	$(PY) -m pytest -q

# Regenerate the committed example files with the project's own writer.
examples: $(STAMP)
	$(PY) tools/make_examples.py examples

# The README's pictures, drawn from the bundled examples by rtmschema itself.
pictures: $(STAMP)
	$(VENV)/bin/rtmschema preview examples/walk.rtm -o docs/img/walk-pose.png --frame 0 5
	$(VENV)/bin/rtmschema plot examples/broken.rtm -o docs/img/broken-curves.png --bones LeftArm RightArm LeftFoot

bench: $(STAMP)
	$(PY) tools/bench.py

# Coverage-guided fuzzing for FUZZ_SECONDS; what breaks something lands in tests/data/regressions/.
FUZZ_SECONDS ?= 600
fuzz: $(STAMP)
	$(PY) tools/fuzz_atheris.py -max_total_time=$(FUZZ_SECONDS) -report_slow_units=1 -print_final_stats=1

# Mutation testing (slow: a pytest run per mutant; never in CI): docs/mutation.md.
# MODULES="rtmschema/fileio.py ..." runs only those (see tools/mutate.py).
mutate: $(STAMP)
	$(PY) -m pip install -q -e '.[mutate]'
	$(PY) tools/mutate.py $(MODULES)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis .mutate
