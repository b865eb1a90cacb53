# `make bench`: speed of the firmware's hot path on the host, every row the
# median and spread of repetitions taken in one run, the ratios between
# methods timed in the same repetitions (docs/performance.md says what each
# row measures); then the simulator's steps/s. The MCU's instructions per
# step are in `make size`. Never part of `make test`.
#
#   make bench                  table on stdout, build/bench/bench.json
#   make bench BENCH_REPS=31    more repetitions per row (default 15)
#   make bench BENCH_SIM=0      without the loop-rate rows (LCM, simulator, closed loop,
#                               the in-process loop, Gymnasium)
#   make bench BENCH_SYSTEM=0   without the whole-program rows (MCU steps, make run,
#                               make pil, the paper's sweep)
#   make bench BENCH_SWEEP=0    those rows without the sweep

BENCH_DIR   := $(BUILD)/bench
BENCH_REPS  ?= 15
BENCH_SIM   ?= 1
BENCH_HDR   := tests/bench/bench.h
BENCH_HOST  := $(BENCH_DIR)/bench_host
BENCH_HOST_SRCS := tests/bench/bench_host.c tests/bench/bench_km.c \
                   tests/bench/bench_step.c tests/bench/bench_beams.c \
                   tests/bench/bench_util.c

# The loop-rate rows: a bare LCM ping-pong (tests/bench/lcm_pingpong.c),
# it2sim against a trivial responder, the closed loop (bench_loop.py).
BENCH_PINGPONG := $(BENCH_DIR)/lcm_pingpong
# The cost of the messages' tags (tests/bench/bench_tag.c: hal/host's
# hal_host_seal, as it2nav links it): always run, it needs no bus.
BENCH_TAG := $(BENCH_DIR)/bench_tag
BENCH_LOOP_DEPS := $(if $(filter 1,$(BENCH_SIM)),$(BENCH_PINGPONG) $(SIM) $(HOST)/it2nav $(LCM_PY_STAMP) lcm-net \
                   $(HOST)/it2inproc $(BENCH_DIR)/bench_inproc $(GYM_STAMP) $(ENV_LIB))
BENCH_LOOP_JSON := $(if $(filter 1,$(BENCH_SIM)),$(BENCH_DIR)/loop.json)

# The whole-program rows (bench_system.py): `make size`'s QEMU bench, then
# make run, make pil and a sweep, timed.
BENCH_SYSTEM ?= 1
BENCH_SWEEP  ?= 1
BENCH_SYSTEM_JSON := $(if $(filter 1,$(BENCH_SYSTEM)),$(BENCH_DIR)/system.json)

# The in-process loop and its compute bound (tests/bench/bench_inproc.c):
# the firmware, hal/inproc and the simulator library, as it2inproc links them.
BENCH_INPROC := $(BENCH_DIR)/bench_inproc
BENCH_INPROC_JSON := $(if $(filter 1,$(BENCH_SIM)),$(BENCH_DIR)/inproc.json)
BENCH_GYM_JSON := $(if $(filter 1,$(BENCH_SIM)),$(BENCH_DIR)/gym.json)
BENCH_INPROC_OBJS := $(HOST)/obj/hal/inproc/hal_inproc.o $(HOST)/obj/hal/host/hal_host_store.o \
                     $(HOST)/obj/hal/host/hal_host_params.o

$(BENCH_INPROC): tests/bench/bench_inproc.c tests/bench/bench_util.c $(BENCH_HDR) \
                 $(BENCH_INPROC_OBJS) $(SIM_LIB) $(FW_LIB)
	@mkdir -p $(@D)
	$(CC) $(HOST_C99_CFLAGS) $(FW_INC) -Ihal/inproc -Isim/include tests/bench/bench_inproc.c \
	  tests/bench/bench_util.c $(BENCH_INPROC_OBJS) $(SIM_LIB) $(FW_LIB) $(SIM_LIB_LIBS) -o $@

$(BENCH_TAG): tests/bench/bench_tag.c tests/bench/bench_util.c $(BENCH_HDR) $(HOSTHAL_OBJS) \
              $(LCM_C_OBJS) $(FW_LIB)
	@mkdir -p $(@D)
	$(CC) $(HOSTHAL_CFLAGS) tests/bench/bench_tag.c tests/bench/bench_util.c $(HOSTHAL_OBJS) \
	  $(LCM_C_OBJS) $(FW_LIB) $(LCM_LIBS) $(HOSTHAL_LIBS) -lm -o $@

$(BENCH_PINGPONG): tests/bench/lcm_pingpong.c $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOST_C99_CFLAGS) $(LCM_CFLAGS) $< $(LCM_LIBS) -o $@

# PyIT2FLS, the Python KM the bench compares against, in the project's venv
# (never the system's): the bench extra of it2lab; a stamp of our own.
PYIT2FLS_STAMP   := $(VENV)/.it2-bench.stamp

# The rule-count rows: firmware/net, firmware/km and the math and PRNG of
# firmware/common (the sources mk/net.mk's variants use) built once per
# IT2_SETS into build/bench/sets<n>/. Sets for n != 3 come from it2fnn.c's
# evenly spread initial sets (it2_config.h's tables are for 3).
BENCH_SETS := 2 3 4 5
BENCH_RULES_SRCS := tests/bench/bench_rules.c tests/bench/bench_step.c \
                    tests/bench/bench_util.c
BENCH_FW_SRCS := $(sort $(wildcard firmware/net/*.c firmware/km/*.c)) \
                 firmware/common/it2_math.c firmware/common/it2_rng.c

$(BENCH_HOST): $(BENCH_HOST_SRCS) $(BENCH_HDR) $(FW_LIB)
	@mkdir -p $(@D)
	$(CC) $(HOST_C99_CFLAGS) -DBENCH_BASELINES=1 $(FW_INC) $(BENCH_HOST_SRCS) $(FW_LIB) -lm -o $@

# $(1): sets per input
define BENCH_SETS_VARIANT
BENCH_OBJS_$(1) := $$(BENCH_FW_SRCS:%.c=$(BENCH_DIR)/sets$(1)/obj/%.o)

$(BENCH_DIR)/sets$(1)/obj/firmware/%.o: firmware/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_CFLAGS) $$(FW_WARN) -DIT2_SETS=$(1) -MMD -MP -c $$< -o $$@

$(BENCH_DIR)/sets$(1)/bench_rules: $$(BENCH_RULES_SRCS) $$(BENCH_HDR) $$(BENCH_OBJS_$(1))
	$$(CC) $$(HOST_C99_CFLAGS) -DBENCH_BASELINES=0 -DIT2_SETS=$(1) $$(FW_INC) \
	  $$(BENCH_RULES_SRCS) $$(BENCH_OBJS_$(1)) -lm -o $$@

BENCH_RULES_BINS += $(BENCH_DIR)/sets$(1)/bench_rules
endef
$(foreach n,$(BENCH_SETS),$(eval $(call BENCH_SETS_VARIANT,$(n))))

.PHONY: bench bench-build bench-py
bench-py: $(PYIT2FLS_STAMP) ## PyIT2FLS (the bench's Python KM) into build/venv
bench-build: $(BENCH_HOST) $(BENCH_RULES_BINS) $(PYIT2FLS_STAMP) $(BENCH_TAG) $(BENCH_LOOP_DEPS)

bench: bench-build ## time KM (against a textbook KM and PyIT2FLS), each agent's step, the scaling, the loop rates; build/bench/bench.json
	@load="$$(cat /proc/loadavg 2>/dev/null)"; \
	$(BENCH_HOST) --reps $(BENCH_REPS) --json $(BENCH_DIR)/host.json --cases $(BENCH_DIR)/km_cases.txt && \
	echo "rule count (one build per IT2_SETS):" && \
	for n in $(BENCH_SETS); do \
	  $(BENCH_DIR)/sets$$n/bench_rules --reps $(BENCH_REPS) --json $(BENCH_DIR)/sets$$n/rules.json || exit 1; \
	done && \
	$(VENV_PY) tests/bench/bench_pyit2fls.py --cases $(BENCH_DIR)/km_cases.txt --reps $(BENCH_REPS) \
	  --json $(BENCH_DIR)/pyit2fls.json && \
	$(BENCH_TAG) --reps $(BENCH_REPS) --json $(BENCH_DIR)/tag.json && \
	$(if $(BENCH_LOOP_JSON),PYTHONPATH=$(LCM_PY_DIR) $(VENV_PY) tests/bench/bench_loop.py \
	  --pingpong $(BENCH_PINGPONG) --sim $(SIM) --json $(BENCH_LOOP_JSON) --reps 5 --episodes 50 && \
	  $(BENCH_INPROC) --map maps/default.json --episodes 50 --reps 5 --json $(BENCH_INPROC_JSON) && \
	  $(VENV_PY) tests/bench/bench_gym.py --json $(BENCH_GYM_JSON) --reps 5 &&) \
	$(if $(BENCH_SYSTEM_JSON),$(MAKE) --no-print-directory size > $(BENCH_DIR)/size.txt && \
	  $(VENV_PY) tests/bench/bench_system.py --mcu $(MCU)/bench.json --json $(BENCH_SYSTEM_JSON) \
	    $(if $(filter 1,$(BENCH_SWEEP)),,--no-sweep) &&) \
	$(VENV_PY) tests/bench/bench_report.py --out $(BENCH_DIR)/bench.json --bench-bin $(BENCH_HOST) \
	  --load-before "$$load" $(BENCH_DIR)/host.json $(BENCH_SETS:%=$(BENCH_DIR)/sets%/rules.json) \
	  $(BENCH_DIR)/pyit2fls.json $(BENCH_DIR)/tag.json $(BENCH_LOOP_JSON) $(BENCH_INPROC_JSON) \
	  $(BENCH_GYM_JSON) \
	  $(BENCH_SYSTEM_JSON)

$(PYIT2FLS_STAMP): tools/pyproject.toml $(IT2_STAMP)
	@$(IT2_PIP) -e 'tools[$(IT2_EXTRAS),bench]'
	@$(VENV_PY) -c 'import pyit2fls' || \
	  { echo "error: bench.mk: pyit2fls not importable after pip install" >&2; exit 1; }
	@touch $@

# Bit-identity of firmware/km against a revision (default HEAD, i.e. the
# last commit): `make bench-km-identity KM_REF=<rev>` (docs/performance.md);
# KM_ID_FLAGS=--clustered-may-differ against a revision from before the
# clustered consequents' shift (docs/km.md): those cases are checked
# against the exact scan instead, and counted;
# `make bench-identity REF=<rev>` also runs the IT2FNN under every
# configuration below with REF's km.c and it2fnn.c and with the tree's.
REF ?= HEAD
KM_REF ?= $(REF)
KM_ID_DIR := $(BENCH_DIR)/km-identity

.PHONY: bench-km-identity
bench-km-identity: $(FW_LIB) ## firmware/km against KM_REF=<rev>, bit for bit, on random and extreme cases
	@mkdir -p $(KM_ID_DIR)/ref/km
	@git show $(KM_REF):firmware/km/km.c > $(KM_ID_DIR)/ref/km/km.c
	@git show $(KM_REF):firmware/km/km.h > $(KM_ID_DIR)/ref/km/km.h
	$(CC) -I$(KM_ID_DIR)/ref $(HOST_CFLAGS) -Dkm_interval=ref_km_interval \
	  -Dkm_firing_sums=ref_km_firing_sums -Dkm_interval_fired=ref_km_interval_fired \
	  -Dkm_firing_dots=ref_km_firing_dots -Dkm_interval_dotted=ref_km_interval_dotted -c \
	  $(KM_ID_DIR)/ref/km/km.c -o $(KM_ID_DIR)/ref_km.o
	$(CC) $(HOST_C99_CFLAGS) $(FW_INC) -Itests/unit -Itests/unit/support tests/bench/km_identity.c \
	  tests/unit/support/km_brute.c $(KM_ID_DIR)/ref_km.o $(FW_LIB) -lm -o $(KM_ID_DIR)/km_identity
	$(KM_ID_DIR)/km_identity $(KM_ID_CASES) $(KM_ID_FLAGS)

# The error on clustered consequents, the tree's and KM_REF's km.c side by
# side (docs/km.md, "Clustered consequents"): `make bench-km-cluster
# KM_REF=<rev> [KM_CLUSTER_ARGS="centre spread n cases"]`.
.PHONY: bench-km-cluster
bench-km-cluster: $(FW_LIB) ## KM's error on clustered consequents (5 +- 3e-4, 1024 rules), the tree's and KM_REF's
	@mkdir -p $(KM_ID_DIR)/ref/km
	@git show $(KM_REF):firmware/km/km.c > $(KM_ID_DIR)/ref/km/km.c
	@git show $(KM_REF):firmware/km/km.h > $(KM_ID_DIR)/ref/km/km.h
	$(CC) -I$(KM_ID_DIR)/ref $(HOST_CFLAGS) -Dkm_interval=ref_km_interval \
	  -Dkm_firing_sums=ref_km_firing_sums -Dkm_interval_fired=ref_km_interval_fired \
	  -Dkm_firing_dots=ref_km_firing_dots -Dkm_interval_dotted=ref_km_interval_dotted -c \
	  $(KM_ID_DIR)/ref/km/km.c -o $(KM_ID_DIR)/ref_km.o
	$(CC) $(HOST_C99_CFLAGS) $(FW_INC) -Itests/unit -Itests/unit/support tests/bench/km_cluster.c \
	  tests/unit/support/km_brute.c $(KM_ID_DIR)/ref_km.o $(FW_LIB) -lm -o $(KM_ID_DIR)/km_cluster
	$(KM_ID_DIR)/km_cluster $(KM_CLUSTER_ARGS)

NET_ID_DIR := $(BENCH_DIR)/net-identity
NET_ID_CONFIGS := "-DIT2_SETS=2" "-DIT2_SETS=3" "-DIT2_SETS=4" "-DIT2_SETS=5" \
  "-DIT2_RULE_BASE=IT2_RULES_DIAGONAL" "-DKM_MAX_RULES=255" "-DKM_WITH_ITERATIVE=0"
NET_ID_SRCS := firmware/km/km_sort.c firmware/net/it2_rules.c firmware/net/it2_set.c \
  firmware/common/it2_math.c firmware/common/it2_rng.c

.PHONY: bench-identity
bench-identity: bench-km-identity ## firmware/km and the IT2FNN against REF=<rev>, bit for bit
	@mkdir -p $(NET_ID_DIR)/ref/km $(NET_ID_DIR)/ref/net
	@git show $(REF):firmware/km/km.c > $(NET_ID_DIR)/ref/km/km.c
	@git show $(REF):firmware/net/it2fnn.c > $(NET_ID_DIR)/ref/net/it2fnn.c
	@for cfg in $(NET_ID_CONFIGS); do \
	  $(CC) $(HOST_CFLAGS) $$cfg tests/bench/net_identity.c firmware/km/km.c firmware/net/it2fnn.c \
	    $(NET_ID_SRCS) -lm -o $(NET_ID_DIR)/ours || exit 1; \
	  $(CC) $(HOST_CFLAGS) $$cfg tests/bench/net_identity.c $(NET_ID_DIR)/ref/km/km.c \
	    $(NET_ID_DIR)/ref/net/it2fnn.c $(NET_ID_SRCS) -lm -o $(NET_ID_DIR)/ref/net_identity || exit 1; \
	  a=$$($(NET_ID_DIR)/ours); b=$$($(NET_ID_DIR)/ref/net_identity); \
	  if [ "$$a" = "$$b" ]; then echo "net_identity $$cfg: $$a, identical"; \
	  else echo "net_identity $$cfg: DIFFERENT: ours $$a, $(REF) $$b"; exit 1; fi; \
	done
