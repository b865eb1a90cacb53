# The Gymnasium environment It2Nav-v0 (tools/it2lab/gym.py, docs/gym.md):
# gymnasium and the it2lab package (editable, so the checkout is what
# runs) into build/venv, beside the library it loads (mk/env.mk). After
# lcm (the venv), env and viz (it2-record, which its suite records with).

GYM_VERSION := 1.4.0
GYM_STAMP   := $(VENV)/.gymnasium-$(GYM_VERSION).stamp
GYM_RUNNER  := $(HOST)/tests/gym-tests
GYM_SRCS    := $(sort $(wildcard tests/gym/*.py) $(wildcard tools/it2lab/*.py))

.PHONY: gym
gym: $(GYM_STAMP) $(ENV_LIB) ## install It2Nav-v0 (gymnasium, it2lab) into build/venv; `import it2lab.gym`

$(GYM_STAMP): tools/pyproject.toml $(LCM_STAMP)
	@$(VENV_PY) -m pip install -q --disable-pip-version-check --no-input \
	  'gymnasium==$(GYM_VERSION)' '$(filter numpy==%,$(PAPER_PY_PINS))'
	@$(VENV_PY) -m pip install -q --disable-pip-version-check --no-input --no-deps -e tools
	@$(VENV_PY) -c 'import gymnasium, it2lab' || \
	  { echo "error: gym.mk: gymnasium or it2lab not importable after pip install" >&2; exit 1; }
	@touch $@

# The suite: check_env, determinism, the vector, the firmware's reward
# along a SIL episode (over LCM: it2sim and it2nav run).
TESTS_SIL += $(GYM_RUNNER)

$(GYM_RUNNER): $(GYM_SRCS) $(GYM_STAMP) $(ENV_LIB) $(SIM) $(HOST)/it2nav $(VIZ_RECORD) \
               $(LCM_PY_STAMP) | lcm-net
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'IT2_BUILD=$(abspath $(HOST)) IT2_LCM_PY=$(abspath $(LCM_PY_DIR)) \' \
	  '  exec $(abspath $(VENV_PY)) $(abspath tests/gym/run_gym.py) "$$@"' > $@
	@chmod +x $@
