# The main job: train on a map and evaluate, results under build/run/.

MAP      ?= maps/default.json
ALGO     ?= it2fnn-q
SEED     ?= 1
EPISODES ?= 100
NOISE    ?= 0
RUN_DIR  ?= $(BUILD)/run

ARGS     ?=
RUN_BUILD_LOG := $(BUILD)/run-build.log

.PHONY: run

# Installs only what a run needs (not the MCU toolchain the tests use).
# The build's own lines go to a log, shown only when the build fails.
run: ## train IT2FNN-Q 100 episodes on maps/default.json (MAP= ALGO= SEED= EPISODES= NOISE= ARGS="more options")
	@scripts/deps.sh test
	@mkdir -p $(BUILD); start=$$(date +%s); \
	if $(MAKE) -s --no-print-directory host lcm-net it2 > $(RUN_BUILD_LOG) 2>&1; then \
	  echo "build: $(HOST)/it2sim, it2nav, it2inproc and $(IT2) ready ($$(( $$(date +%s) - start )) s; log: $(RUN_BUILD_LOG))"; \
	else cat $(RUN_BUILD_LOG); echo "error: make run: the build failed (log: $(RUN_BUILD_LOG))" >&2; exit 1; fi
	@$(IT2) run --map $(MAP) --algo $(ALGO) --episodes $(EPISODES) \
	  --seed $(SEED) --noise $(NOISE) --out $(RUN_DIR) $(RUN_LCM) $(ARGS)
