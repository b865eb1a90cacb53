# The deep-RL comparison (docs/results.md, "Deep RL"): Stable-Baselines3
# (it brings torch, several GB) in a venv of its own, build/venv-drl, with
# gymnasium and it2lab: the drl extra (tools/pyproject.toml), and its own
# build/venv-drl/bin/it2. Opt-in: never part of `make test` or .ci/run.

DRL_VENV    := $(BUILD)/venv-drl
DRL_PY      := $(DRL_VENV)/bin/python
DRL_STAMP   := $(DRL_VENV)/.it2-drl.stamp

.PHONY: drl
drl: $(DRL_STAMP) $(ENV_LIB) ## install Stable-Baselines3 (torch, several GB) into build/venv-drl for the deep-RL study

$(DRL_STAMP): tools/pyproject.toml
	@mkdir -p $(DRL_VENV)
	@[ -x $(DRL_PY) ] || $(PYTHON) -m venv $(DRL_VENV)
	@$(DRL_PY) -m pip install -q --disable-pip-version-check --no-input -e 'tools[drl]'
	@echo '$(IT2_LCM_GEN)' > $$(echo $(DRL_VENV)/lib/python3*/site-packages)/it2nav-lcmtypes.pth
	@$(DRL_PY) -c 'import stable_baselines3, torch, it2lab' || \
	  { echo "error: drl.mk: stable-baselines3 or it2lab not importable after pip install" >&2; exit 1; }
	@touch $@
