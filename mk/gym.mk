# The Gymnasium environment It2Nav-v0 (tools/it2lab/gym.py, docs/gym.md):
# the gym extra of it2lab (mk/it2.mk) in build/venv, beside the library it
# loads (mk/env.mk). After it2, env and viz (it2-record, which its suite
# records with).

GYM_STAMP   := $(IT2_STAMP)
GYM_RUNNER  := $(HOST)/tests/gym-tests
GYM_SRCS    := $(sort $(wildcard tests/gym/*.py) $(wildcard tools/it2lab/*.py))

.PHONY: gym
gym: $(GYM_STAMP) $(ENV_LIB) ## install It2Nav-v0 (gymnasium, it2lab) into build/venv; `import it2lab.gym`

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
