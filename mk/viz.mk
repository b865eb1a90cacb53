# Watching and recording runs (docs/tools.md): lcm-spy with our types, runs
# recorded into LCM logs and played back, a live window (it2 watch),
# PNG/GIF renders of a log (it2 render), and their tests.
#
# Variables for other fragments:
#   VIZ_STAMP        order after this to have matplotlib, numpy and pillow
#                    (the viz extra of it2lab, mk/it2.mk) in $(VENV)
#   LCM_DEFAULT_URL  LCM's own default URL: where spy, watch and replay listen
#                    or publish unless LCM_URL= says otherwise
#   RUN_LCM          `--lcm URL` for it2 run when the user asked for
#                    a watchable run (LCM_URL=... or WATCH=1), else empty

VIZ_STAMP  := $(IT2_STAMP)
VIZ_RECORD := $(HOST)/it2-record

LCM_DEFAULT_URL := udpm://239.255.76.67:7667?ttl=0
LCM_URL ?=
VIZ_URL  = $(or $(LCM_URL),$(LCM_DEFAULT_URL))
RUN_LCM  = $(if $(or $(LCM_URL),$(WATCH)),--lcm '$(VIZ_URL)')

LOG     ?= $(BUILD)/log/run.lcmlog
SPEED   ?= 1
LOG_RUN_DIR = $(basename $(LOG)).run
VIZ_ENV  = IT2_VENV=$(abspath $(VENV)) IT2_BUILD=$(abspath $(HOST))

.PHONY: viz viz-deps spy log replay watch render

viz: $(VIZ_STAMP) $(LCM_PY_STAMP) $(VIZ_RECORD) ## Python packages of watch/render into build/venv, and it2-record

# it2 log records with this (lcm-logger's file format, an unbounded
# subscription queue). Host code, C11, linked with the wheel's liblcm.
$(VIZ_RECORD): tools/it2lab/viz/record.c $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOST_C11_CFLAGS) -D_POSIX_C_SOURCE=200809L $(LCM_CFLAGS) \
	  $< -o $@ $(LCM_LIBS)

# Never stops `make test` by itself: the viz tests fail, each with a line
# saying what is missing, when a package could not be installed.
viz-deps: deps
	@scripts/deps.sh viz || echo "warning: viz.mk: scripts/deps.sh viz failed: the viz tests will fail" >&2

spy: viz-deps ## lcm-spy showing every IT2_* channel decoded (LCM_URL=, default LCM's)
	@$(MAKE) -s --no-print-directory lcm-net it2 $(LCM_TYPES_JAR)
	@IT2_VENV=$(abspath $(VENV)) IT2_TYPES_JAR=$(abspath $(LCM_TYPES_JAR)) $(IT2) spy --lcm '$(VIZ_URL)'

log: deps ## record a run (MAP= ALGO= SEED= EPISODES= NOISE=) into build/log/run.lcmlog (LOG=; WATCH=1 to watch it)
	@$(MAKE) -s --no-print-directory host lcm-net it2 $(VIZ_RECORD)
	@$(VIZ_ENV) $(IT2) log --out $(LOG) $(RUN_LCM) -- --map $(MAP) --algo $(ALGO) \
	  --episodes $(EPISODES) --seed $(SEED) --noise $(NOISE) --out $(LOG_RUN_DIR)

replay: ## play LOG= back on LCM_URL (default LCM's) at SPEED=, for spy and watch
	@$(MAKE) -s --no-print-directory lcm-net it2
	@$(VIZ_ENV) $(IT2) replay $(LOG) --speed $(SPEED) --lcm '$(VIZ_URL)'

watch: viz-deps ## live window on LCM_URL (default LCM's): map, robot, beams, path (MAP=)
	@$(MAKE) -s --no-print-directory lcm-net it2
	@$(VIZ_ENV) $(IT2) watch --map $(MAP) --lcm '$(VIZ_URL)'

render: ## PNG of the paths and GIF of the eval episode of LOG=, beside it
	@$(MAKE) -s --no-print-directory it2
	@$(VIZ_ENV) $(IT2) render $(LOG) $(if $(filter command line,$(origin MAP)),--map $(MAP)) \
	  --out $(basename $(LOG)).png --gif $(basename $(LOG)).gif

# The viz suite as one executable for scripts/run-tests (CMocka-like summary
# lines, one per case). What needs a package that may fail to install (the
# PyPI ones, a JDK for the types jar) is only tried here: without it the
# runner still runs, and the cases that need it fail saying what is missing,
# while the rest of `make test` goes on.
VIZ_RUNNER   := $(HOST)/tests/viz-tests
VIZ_TEST_SRC := $(sort $(wildcard tests/viz/*.py) $(wildcard tools/it2lab/viz/*.py tools/it2lab/run/*.py))
VIZ_JAR_DEP  := $(if $(shell command -v javac 2>/dev/null),$(LCM_TYPES_JAR))

TESTS_SIL += $(VIZ_RUNNER)
test: viz-deps

$(VIZ_RUNNER): $(VIZ_TEST_SRC) tools/pyproject.toml $(LCM_PY_STAMP) $(IT2_STAMP) $(VIZ_RECORD) $(SIM) $(HOST)/it2nav \
               $(VIZ_JAR_DEP) | lcm-net
	@$(MAKE) -s --no-print-directory $(VIZ_STAMP) || \
	  echo "warning: viz.mk: the viz Python packages did not install: their tests will fail" >&2
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'IT2_VENV=$(abspath $(VENV)) \' \
	  'IT2_TYPES_JAR=$(abspath $(LCM_TYPES_JAR)) IT2_BUILD=$(abspath $(HOST)) \' \
	  '  exec $(abspath $(VENV_PY)) $(abspath tests/viz/run_viz.py) "$$@"' > $@
	@chmod +x $@
