# The course's commands. `make lab` opens the course, `make test` runs every test;
# both create .venv from environment.txt first if it is missing or out of date.

PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LAB_DIR ?= notebooks
PYTEST_ARGS ?=
# nbgrader runs alembic, and the notebooks' kernel runs python, from the venv.
export PATH := $(abspath $(BIN)):$(PATH)
# Every command (the tests, Lab's kernels, the release, the grader) imports this course's
# rotkit, whatever the venv has installed (e.g. rotkit installed from another checkout).
export PYTHONPATH := $(CURDIR)$(if $(PYTHONPATH),:$(PYTHONPATH))
# make test ASSIGNMENT=quaternions: the tests of one assignment (tests/conftest.py)
ASSIGNMENT ?=

.PHONY: lab test test-fast bench lint format release clean-venv i18n new-exercise

$(STAMP): environment.txt pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "$(PYTHON) not found: set PYTHON=/path/to/python3.11"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r environment.txt
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps -e .
	touch $(STAMP)

# Jupyter refuses to run as root without --allow-root (containers, CI machines).
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root)

# The student's view (nbgrader's Validate and Assignments, without the instructor's Create
# Assignment, Formgrader and Courses) for the release, the instructor's for the sources:
# lab/student-view/ goes first on Jupyter's config path (see lab/README.md).
LAB_VIEW ?= $(if $(filter solutions solutions/,$(LAB_DIR)),instructor,student)
LAB_CONFIG_PATH := $(if $(filter student,$(LAB_VIEW)),$(abspath lab/student-view))
LAB_ENV := $(if $(LAB_CONFIG_PATH),JUPYTER_CONFIG_PATH="$(LAB_CONFIG_PATH)$(if $(JUPYTER_CONFIG_PATH),:$(JUPYTER_CONFIG_PATH))")

lab: $(STAMP)
	$(LAB_ENV) $(BIN)/jupyter lab --notebook-dir=$(LAB_DIR) $(ROOT_FLAG) $(LAB_ARGS)

test: $(STAMP)
	$(BIN)/ruff check rotkit tests benchmarks
	$(BIN)/python -m pytest $(if $(ASSIGNMENT),--assignment=$(ASSIGNMENT)) $(PYTEST_ARGS)

# While working: every test but those marked slow (tests/conftest.py, SLOW: the notebooks,
# kernels, class grading, bubblewrap, PostgreSQL, the browser, Dask, the sweeps over every
# exercise and many students), a few minutes.
test-fast: $(STAMP)
	$(BIN)/ruff check rotkit tests benchmarks
	$(BIN)/python -m pytest -m "not slow" $(if $(ASSIGNMENT),--assignment=$(ASSIGNMENT)) $(PYTEST_ARGS)

bench: $(STAMP)
	$(BIN)/python -m benchmarks

lint: $(STAMP)
	$(BIN)/ruff check rotkit tests benchmarks
	$(BIN)/ruff format --check rotkit tests benchmarks

format: $(STAMP)
	$(BIN)/ruff format rotkit tests benchmarks
	$(BIN)/ruff check --fix rotkit tests benchmarks

clean-venv:
	rm -rf $(VENV)

# make new-exercise ASSIGNMENT=quaternions NOTEBOOK=02-combined-rotations ID=ex_my_turns
# [TITLE="…"]: the scenario module, its key and the six cells, ready to fill in
# (solutions/README.md, "Adding an exercise").
new-exercise: $(STAMP)
	@test -n "$(ASSIGNMENT)" -a -n "$(NOTEBOOK)" -a -n "$(ID)" || { echo "usage: make new-exercise ASSIGNMENT=… NOTEBOOK=… ID=ex_… [TITLE=…]"; exit 1; }
	$(BIN)/python -m rotkit.classroom.new_exercise "$(ASSIGNMENT)" "$(NOTEBOOK)" "$(ID)" --title "$(TITLE)"

# The feedback's translations (rotkit/grading/i18n.py): extract every _()/ngettext()/N_()
# message into rotkit.pot, merge it into each language's .po (translate what is new or
# fuzzy there), compile the .mo files (committed: nothing is compiled at install time).
# rotkit/classroom holds the grader's own messages to the students (notes, why no answer).
LOCALE := rotkit/grading/locale
BABEL_EXTRACT := --mapping-file=babel.cfg --project=rotkit --version=0.1.0 \
	--copyright-holder="the rotkit course" --add-location=file --sort-output --width=100
i18n: $(STAMP)
	$(BIN)/pybabel extract $(BABEL_EXTRACT) --output-file=$(LOCALE)/rotkit.pot rotkit/grading rotkit/classroom
	$(BIN)/pybabel update --input-file=$(LOCALE)/rotkit.pot --output-dir=$(LOCALE) --domain=rotkit \
		--ignore-obsolete --width=100
	$(BIN)/pybabel compile --directory=$(LOCALE) --domain=rotkit --statistics

# The function exercises' fixed inputs, written once as data beside their keys
# (rotkit/grading/catalog/<assignment>/<scenario>_inputs.json): derived again, written where the
# derivation changed (make inputs INPUTS_ARGS=--check only says which are stale; the tests fail then).
.PHONY: inputs
inputs: $(STAMP)
	$(BIN)/python -m rotkit.grading.catalog.inputs $(INPUTS_ARGS)

# --- class grading (rotkit.classroom) ---
# make release | make collect ZIP=download.zip [ASSIGNMENT=rotations] [ROSTER=worksheet.csv]
# [LMS=moodle|canvas] [ID_COLUMN=...] [REGEXP=...] | make grade [GRADE_ARGS="--force -j 8 rotations"] |
# make grades-csv [LMS=moodle|canvas ROSTER=... [ASSIGNMENT=...]] |
# make feedback-zip ROSTER=worksheet.csv [ASSIGNMENT=...] | make report [ASSIGNMENT=...].  See rotkit/classroom/README.md.
GRADE_ARGS ?=
# SCHEDULER=tcp://host:8786: grade on the workers of that Dask scheduler (classroom README)
SCHEDULER ?=
CLASSROOM := $(BIN)/python -m rotkit.classroom

.PHONY: release collect grade grades-csv feedback-zip report student-dist
LMS_ARGS = $(if $(ROSTER),--roster "$(ROSTER)") $(if $(ID_COLUMN),--id-column "$(ID_COLUMN)")

release: $(STAMP)
	$(CLASSROOM) release

collect: $(STAMP)
	@test -n "$(ZIP)" || { echo "usage: make collect ZIP=download.zip [ASSIGNMENT=name]"; exit 1; }
	$(CLASSROOM) collect "$(ZIP)" $(ASSIGNMENT) $(if $(REGEXP),--regexp '$(REGEXP)') \
		$(if $(LMS),--lms $(LMS)) $(LMS_ARGS)

grade: $(STAMP)
	$(CLASSROOM) grade $(GRADE_ARGS) $(if $(SCHEDULER),--scheduler "$(SCHEDULER)")

grades-csv: $(STAMP)
	$(CLASSROOM) export $(if $(LMS),--lms $(LMS) $(LMS_ARGS) $(ASSIGNMENT))

feedback-zip: $(STAMP)
	@test -n "$(ROSTER)" || { echo "usage: make feedback-zip ROSTER=moodle-worksheet.csv [ASSIGNMENT=name]"; exit 1; }
	$(CLASSROOM) feedback-zip $(ASSIGNMENT) $(LMS_ARGS)

report: $(STAMP)
	$(CLASSROOM) report $(ASSIGNMENT)

# make regrade-diff [ASSIGNMENT=...]: what make grade GRADE_ARGS=--force would change (nothing changed)
.PHONY: regrade-diff
regrade-diff: $(STAMP)
	$(CLASSROOM) regrade-diff $(ASSIGNMENT)
# make student-dist ROSTER=roster.csv [ASSIGNMENT=…]: dist/student/ (the key-less wheel, the
# release with its record) and releases/<assignment>.json (the numbers frozen for the term).
student-dist: $(STAMP)
	@test -n "$(ROSTER)" || { echo "usage: make student-dist ROSTER=roster.csv [ASSIGNMENT=name]"; exit 1; }
	$(CLASSROOM) student-dist $(ASSIGNMENT) $(LMS_ARGS)
# --- end class grading ---
