# LCM toolchain: a Python venv holding PyPI `lcm` (its wheel carries liblcm,
# the headers, lcm-gen and lcm.jar), and the types of hal/lcmtypes/*.lcm
# generated for C, C++, Python and Java. Everything lands under build/.
#
# Variables for other fragments:
#   LCM_PREFIX   site-packages dir with the wheel's include/ lib/ bin/ share/
#   LCM_GEN      the native lcm-gen (not the venv's Python wrapper)
#   LCM_CFLAGS   LCM_LIBS   compile and link flags for liblcm (+ glib)
#   LCM_CXXFLAGS C++ flags for code including LCM_CPP_HDRS (headers -isystem)
#   LCM_STAMP    order after this to have the venv and liblcm in place
#   LCM_C_DIR    LCM_C_SRCS LCM_C_HDRS    lcm-gen -c --c-no-pubsub output
#   LCM_CPP_DIR  LCM_CPP_HDRS             lcm-gen --cpp (include <it2nav/x.hpp>)
#   LCM_PY_DIR   LCM_PY_STAMP             lcm-gen --python (the venv finds them: mk/it2.mk)
#   LCM_JAR      lcm.jar;  LCM_TYPES_JAR  our types compiled against it
#   VENV_PY      the venv's python (has `import lcm`)

PYTHON      ?= python3
# The lcm pin of tools/pyproject.toml (its base dependency): the C build
# needs the wheel before the package is installed.
LCM_PIN     := $(shell sed -n 's/.*"\(lcm==[0-9.]*\)".*/\1/p' tools/pyproject.toml)
$(if $(LCM_PIN),,$(error lcm.mk: no "lcm==VERSION" in tools/pyproject.toml))
LCM_PACKAGE := it2nav

# The venv is made from $(PYTHON), so its site-packages path follows that
# interpreter's version: the venv's own once it exists (a file lookup; a
# Python started at every make run cost 0.1 s of `make run`), else asked.
LCM_VENV_SITE := $(firstword $(wildcard $(VENV)/lib/python3*/site-packages))
LCM_PYVER   := $(if $(LCM_VENV_SITE),$(patsubst $(VENV)/lib/python%/site-packages,%,$(LCM_VENV_SITE)),$(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null))
VENV_PY     := $(VENV)/bin/python
LCM_PREFIX  := $(VENV)/lib/python$(LCM_PYVER)/site-packages
LCM_GEN     := $(LCM_PREFIX)/bin/lcm-gen
LCM_JAR     := $(LCM_PREFIX)/share/java/lcm.jar
LCM_STAMP   := $(VENV)/.$(LCM_PIN).stamp

LCM_GLIB_CFLAGS := $(shell pkg-config --cflags glib-2.0 2>/dev/null)
LCM_GLIB_LIBS   := $(shell pkg-config --libs glib-2.0 2>/dev/null)
# The wheel has no .pc file; the rpath is absolute so binaries run from any
# working directory without LD_LIBRARY_PATH. -fno-strict-aliasing because
# lcm_coretypes.h (included by all generated code) decodes floats through
# int32_t pointers: under GCC -O2 strict aliasing the decoded floats read 0.
LCM_CFLAGS  := -fno-strict-aliasing -I$(LCM_PREFIX)/include $(LCM_GLIB_CFLAGS)
LCM_LIBS    := -L$(LCM_PREFIX)/lib -Wl,-rpath,$(abspath $(LCM_PREFIX)/lib) -llcm $(LCM_GLIB_LIBS)

LCM_TYPES   := $(sort $(wildcard hal/lcmtypes/*.lcm))
LCM_NAMES   := $(LCM_TYPES:hal/lcmtypes/%.lcm=%)
LCM_C_DIR   := $(HOST)/gen/c
LCM_C_SRCS  := $(LCM_NAMES:%=$(LCM_C_DIR)/$(LCM_PACKAGE)_%.c)
LCM_C_HDRS  := $(LCM_NAMES:%=$(LCM_C_DIR)/$(LCM_PACKAGE)_%.h)
LCM_CPP_DIR := $(HOST)/gen/cpp
LCM_CPP_HDRS := $(LCM_NAMES:%=$(LCM_CPP_DIR)/$(LCM_PACKAGE)/%.hpp)
LCM_PY_DIR  := $(HOST)/gen/py
LCM_PY_STAMP := $(LCM_PY_DIR)/.stamp
LCM_JAVA_DIR := $(HOST)/gen/java
LCM_TYPES_JAR := $(LCM_JAVA_DIR)/it2nav_types.jar
# Generated code is exempt from our warnings, hence -isystem; the same
# -fno-strict-aliasing as LCM_CFLAGS (seen: every decoded wheel speed read 0).
LCM_CXXFLAGS := -fno-strict-aliasing -isystem $(LCM_CPP_DIR) -isystem $(LCM_PREFIX)/include \
                $(LCM_GLIB_CFLAGS)

.PHONY: lcm lcm-types lcm-net

lcm: $(LCM_STAMP) ## install the LCM toolchain (PyPI lcm) into build/venv
lcm-types: $(LCM_C_SRCS) $(LCM_C_HDRS) $(LCM_CPP_HDRS) $(LCM_PY_STAMP) ## generate C, C++ and Python LCM types

# Reuses a venv another fragment may have made; installs lcm once.
$(LCM_STAMP):
	@mkdir -p $(VENV)
	@[ -x $(VENV_PY) ] || $(PYTHON) -m venv $(VENV)
	@$(VENV_PY) -m pip install -q --disable-pip-version-check --no-input '$(LCM_PIN)'
	@[ -x $(LCM_GEN) ] || { echo "error: lcm.mk: $(LCM_GEN) missing after pip install" >&2; exit 1; }
	@touch $@

# One type per run, so every output depends only on its own .lcm.
$(LCM_C_DIR)/$(LCM_PACKAGE)_%.c $(LCM_C_DIR)/$(LCM_PACKAGE)_%.h: hal/lcmtypes/%.lcm $(LCM_STAMP)
	@mkdir -p $(LCM_C_DIR)
	@$(LCM_GEN) -c --c-no-pubsub --c-cpath $(LCM_C_DIR) --c-hpath $(LCM_C_DIR) $<

$(LCM_CPP_DIR)/$(LCM_PACKAGE)/%.hpp: hal/lcmtypes/%.lcm $(LCM_STAMP)
	@mkdir -p $(LCM_CPP_DIR)
	@$(LCM_GEN) --cpp --cpp-std c++11 --cpp-hpath $(LCM_CPP_DIR) $<

# All types in one run: lcm-gen rewrites the package's __init__.py for each.
$(LCM_PY_STAMP): $(LCM_TYPES) $(LCM_STAMP)
	@rm -rf $(LCM_PY_DIR) && mkdir -p $(LCM_PY_DIR)
	@$(LCM_GEN) --python --ppath $(LCM_PY_DIR) $(LCM_TYPES)
	@touch $@

# Built only on demand (e.g. by `make spy`): needs a JDK, not just a JRE.
$(LCM_TYPES_JAR): $(LCM_TYPES) $(LCM_STAMP)
	@command -v javac >/dev/null && command -v jar >/dev/null || \
	  { echo "error: lcm.mk: javac/jar not found: install a JDK (e.g. openjdk-17-jdk-headless)" >&2; exit 1; }
	@rm -rf $(LCM_JAVA_DIR)/src $(LCM_JAVA_DIR)/classes
	@mkdir -p $(LCM_JAVA_DIR)/src $(LCM_JAVA_DIR)/classes
	@$(LCM_GEN) --java --jpath $(LCM_JAVA_DIR)/src $(LCM_TYPES)
	@javac -nowarn -cp $(LCM_JAR) -d $(LCM_JAVA_DIR)/classes $$(find $(LCM_JAVA_DIR)/src -name '*.java')
	@jar cf $@ -C $(LCM_JAVA_DIR)/classes .

lcm-net: ## make LCM multicast work on loopback (adds a route if none)
	@scripts/lcm-net
