# The Python package it2lab (tools/it2lab/) and its one command, `it2`,
# installed editable into build/venv: the checkout is what runs. Every
# Python version pin is in tools/pyproject.toml; this fragment names only
# the extras to install. After lcm (the venv, the generated types).
#
# Variables for other fragments:
#   IT2         build/venv/bin/it2
#   IT2_STAMP   order after this to have it2lab, its base and IT2_EXTRAS
#   IT2_EXTRAS  the extras the tests use (viz, paper, gym, mcap); ray,
#               bench and drl have targets of their own (make ray,
#               make bench-py, make drl)
#   IT2_PIP     pip of the venv, quiet

IT2        := $(VENV)/bin/it2
IT2_EXTRAS := viz,paper,gym,mcap
IT2_STAMP  := $(VENV)/.it2.stamp
IT2_PIP    := $(VENV_PY) -m pip install -q --disable-pip-version-check --no-input

# The generated LCM types (lcm-gen --python, under build/) are found through
# a path file in the venv's site-packages, not sys.path inserts in every
# tool: one line naming the types of the build the venv belongs to (a
# sanitizer build shares the venv, and its types are the same bytes).
IT2_LCM_PTH := $(LCM_PREFIX)/it2nav-lcmtypes.pth
IT2_LCM_GEN := $(abspath $(dir $(abspath $(VENV)))host/gen/py)

.PHONY: it2
it2: $(IT2_STAMP) $(LCM_PY_STAMP) ## install the it2 command (it2lab, tools/pyproject.toml) into build/venv

$(IT2_STAMP): tools/pyproject.toml $(LCM_STAMP)
	@$(IT2_PIP) -e 'tools[$(IT2_EXTRAS)]'
	@echo '$(IT2_LCM_GEN)' > $(IT2_LCM_PTH)
	@$(IT2) --help >/dev/null || \
	  { echo "error: it2.mk: $(IT2) does not run after pip install" >&2; exit 1; }
	@touch $@
