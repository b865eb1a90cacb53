# The deep-RL comparison (docs/results.md, "Deep RL"): Stable-Baselines3
# (it brings torch, several GB) in a venv of its own, build/venv-drl, with
# gymnasium and it2lab. Opt-in: never part of `make test` or .ci/run.

DRL_VENV    := $(BUILD)/venv-drl
DRL_PY      := $(DRL_VENV)/bin/python
SB3_VERSION := 2.9.2
DRL_STAMP   := $(DRL_VENV)/.sb3-$(SB3_VERSION).stamp

.PHONY: drl
drl: $(DRL_STAMP) $(ENV_LIB) ## install Stable-Baselines3 (torch, several GB) into build/venv-drl for the deep-RL study

$(DRL_STAMP): tools/pyproject.toml
	@mkdir -p $(DRL_VENV)
	@[ -x $(DRL_PY) ] || $(PYTHON) -m venv $(DRL_VENV)
	@$(DRL_PY) -m pip install -q --disable-pip-version-check --no-input \
	  'stable-baselines3==$(SB3_VERSION)' 'gymnasium==$(GYM_VERSION)' \
	  '$(filter numpy==%,$(PAPER_PY_PINS))'
	@$(DRL_PY) -m pip install -q --disable-pip-version-check --no-input --no-deps -e tools
	@$(DRL_PY) -c 'import stable_baselines3, torch, it2lab' || \
	  { echo "error: drl.mk: stable-baselines3 or it2lab not importable after pip install" >&2; exit 1; }
	@touch $@
