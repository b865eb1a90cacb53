# The main job: train on a map and evaluate, results under build/run/.

MAP      ?= maps/default.json
ALGO     ?= it2fnn-q
SEED     ?= 1
EPISODES ?= 100
NOISE    ?= 0
RUN_DIR  ?= $(BUILD)/run

.PHONY: run

# Installs only what a run needs (not the MCU toolchain the tests use).

run: ## train IT2FNN-Q 100 episodes on maps/default.json (MAP= ALGO= SEED= EPISODES= NOISE=)
	@scripts/deps.sh test
	@$(MAKE) -s --no-print-directory host lcm-net it2
	$(IT2) run --map $(MAP) --algo $(ALGO) --episodes $(EPISODES) \
	  --seed $(SEED) --noise $(NOISE) --out $(RUN_DIR) $(RUN_LCM)
