# Reproducing the paper (docs/results.md): the sweep of algorithms x seeds x
# maps x noise (it2 sweep), its summary, the shortest paths (it2 planner)
# and the figures (it2 figures). Neither the sweep nor the figures is part
# of `make test`; tests/paper/ (in TESTS_SIL) is their smoke test.
#
#   make sweep     3 algorithms x SEEDS on MAPS, noise SWEEP_NOISE, then
#                  GEN_ALGOS x SEEDS on GEN_MAPS (noise GEN_NOISE): build/sweep/
#   make figures   build/figures/ from build/sweep/; cited PNGs to docs/img/
#   make paper     sweep, then figures
#
# The sweep resumes: finished runs of the same settings (config_id) are kept;
# runs of other settings go to directories of their own. After changing the
# model or the simulator, remove build/sweep/ (or give SWEEP_DIR=) to measure
# again. Where a map x algorithm x noise of SWEEP_DIR holds runs of several
# settings, `make figures CONFIG_ID=ID[,ID...]` names the ones to draw.
#
# `make sweep SWEEP_ENGINE=ray [RAY_ADDRESS=HOST:6379]` runs each experiment
# as a task on a Ray cluster (a local Ray instance without RAY_ADDRESS);
# `make ray` installs Ray (the ray extra) into build/venv, a stamp of its own,
# needed only by that engine and by the smoke suite: `make run` and `make
# test-unit` never install it (docs/tools.md, "Sweeps on a cluster").

ALGOS       ?= it2fnn-q,fnn-q,bp-q
SEEDS       ?= 1-30
MAPS        ?= maps/default.json
SWEEP_NOISE ?= 0,0.05
GEN_ALGOS   ?= it2fnn-q
GEN_MAPS    ?= maps/corridor.json,maps/cluttered.json,maps/u-trap.json,maps/narrow-gap.json,maps/dead-end.json
GEN_NOISE   ?= 0
EPISODES    ?= 100
JOBS        ?=
SWEEP_DIR   ?= $(BUILD)/sweep
FIGURES_DIR ?= $(BUILD)/figures
CONFIG_ID   ?=
SWEEP_ENGINE ?= local
RAY_ADDRESS ?=
PAPER_DOC   := docs/results.md

# matplotlib, numpy, scipy: the paper extra, in IT2_EXTRAS (mk/it2.mk).
PAPER_PY_STAMP := $(IT2_STAMP)

# Ray for it2 sweep --engine ray: the ray extra (its wheel carries raylet
# and GCS), added to the venv's it2lab.
RAY_STAMP   := $(VENV)/.it2-ray.stamp

PAPER_JOBS  = $(if $(JOBS),--jobs $(JOBS))
SWEEP_RAY   = $(filter ray,$(SWEEP_ENGINE))
PAPER_ENGINE = $(if $(SWEEP_RAY),--engine ray $(if $(RAY_ADDRESS),--address $(RAY_ADDRESS)))
PAPER_TEST  := $(HOST)/tests/paper-tests
PAPER_SRCS  := $(sort $(wildcard tools/it2lab/study/*.py tools/it2lab/common/*.py tests/paper/*.py))

# The type-2 study's statistics and tool (it2 type2): no sweep, no Ray.
TYPE2_TEST := $(HOST)/tests/type2-tests
TYPE2_SRCS := tests/paper/run_type2_tests.py tools/it2lab/study/type2.py tools/it2lab/study/stats.py \
              tools/it2lab/study/sweep.py

TESTS_SIL += $(PAPER_TEST) $(TYPE2_TEST)

.PHONY: sweep figures paper ray

sweep: host lcm-net $(PAPER_PY_STAMP) $(if $(SWEEP_RAY),$(RAY_STAMP)) ## the paper's sweep into build/sweep/ (SEEDS= MAPS= ALGOS= JOBS= SWEEP_ENGINE=ray RAY_ADDRESS= ...)
	$(IT2) sweep --algos $(ALGOS) --seeds $(SEEDS) --maps $(MAPS) --episodes $(EPISODES) \
	  --noise $(SWEEP_NOISE) $(PAPER_JOBS) $(PAPER_ENGINE) --out $(SWEEP_DIR)
	$(if $(strip $(GEN_MAPS)),$(IT2) sweep --algos $(GEN_ALGOS) --seeds $(SEEDS) --maps $(GEN_MAPS) \
	  --episodes $(EPISODES) --noise $(GEN_NOISE) $(PAPER_JOBS) $(PAPER_ENGINE) --out $(SWEEP_DIR))

ray: $(RAY_STAMP) ## Ray (it2 sweep --engine ray; the ray extra) into build/venv

figures: host lcm-net $(PAPER_PY_STAMP) ## Fig. 6-10 and Table 2 into build/figures/ from build/sweep/ (CONFIG_ID=)
	$(IT2) figures $(SWEEP_DIR) --out $(FIGURES_DIR) \
	  $(if $(CONFIG_ID),--config-id $(CONFIG_ID)) --docs $(PAPER_DOC)

paper: sweep ## the sweep, then the figures
	@$(MAKE) --no-print-directory figures

$(RAY_STAMP): tools/pyproject.toml $(IT2_STAMP)
	@$(IT2_PIP) -e 'tools[$(IT2_EXTRAS),ray]'
	@$(VENV_PY) -c 'import ray' || \
	  { echo "error: paper.mk: ray not importable after pip install" >&2; exit 1; }
	@touch $@

# The smoke suite (pytest) as one executable for scripts/run-tests.
$(PAPER_TEST): $(PAPER_SRCS) $(SIM) $(HOST)/it2nav $(HOST)/it2inproc $(PAPER_PY_STAMP) $(RAY_STAMP) | lcm-net
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'exec $(PYTEST) $(abspath tests/paper/run_paper_tests.py) "$$@"' > $@
	@chmod +x $@

$(TYPE2_TEST): $(TYPE2_SRCS) $(PAPER_PY_STAMP)
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'exec $(PYTEST) $(abspath tests/paper/run_type2_tests.py) "$$@"' > $@
	@chmod +x $@
