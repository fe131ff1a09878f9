# The two set-up commands of the README: `make demo` and `make test`.
# Each creates its own virtual environment and installs what it needs.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: demo test guard lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,op3,video,postgres]'
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/ruff check src tests examples
	$(BIN)/pytest -q

guard: $(STAMP)
	$(BIN)/qwalk guard

lint: $(STAMP)
	$(BIN)/ruff check src tests examples
	$(BIN)/ruff format --check src tests examples

# The main job on the embedded default (Wolfgang, SQLite in studies/): a short study seeded with
# the hand-tuned walk and the committed baseline, its best trial exported, and that parameter set
# run through the protocol.
demo: $(STAMP)
	mkdir -p studies
	$(BIN)/qwalk plot --robot wolfgang --cmd 0.2 0 0 --seconds 3 --out studies/demo_trajectory.png
	$(BIN)/qwalk optimize --robot wolfgang --study wolfgang-demo --trials 30 --jobs 2 --enqueue default \
		--enqueue studies/wolfgang/best.yaml
	$(BIN)/qwalk export --robot wolfgang --study wolfgang-demo --out studies/demo_best.yaml
	$(BIN)/qwalk evaluate --robot wolfgang --params studies/demo_best.yaml

bench: $(STAMP)
	$(BIN)/qwalk bench

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
