# Set-up is part of every target: a fresh clone needs only `make demo` or `make test`.
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# The Kaitai Struct compiler (npm) that the Kaitai export tests run.
KSC    := tools/kaitai/node_modules/.installed

.PHONY: demo test examples bench clean

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q -e '.[test]'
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

bench: $(STAMP)
	$(PY) -m pip install -q armaio==0.1.0
	$(PY) tools/bench.py

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
