# The docs check (tests/docs/check_docs.py): every command README.md and
# docs/*.md show exists, every repository file they name exists, every
# figure of the README's results table is in the section it links to, and
# the pages keep their word counts. One executable in TESTS_SIL, after
# every fragment whose programs the docs name (it runs their --help).

DOCS_RUNNER := $(HOST)/tests/docs-tests
DOCS_SRCS   := tests/docs/check_docs.py tests/lib/cmocka_runner.py

TESTS_SIL += $(DOCS_RUNNER)
# Sanitizers change nothing the docs say, and the docs name build/host/.
ASAN_SKIP += $(DOCS_RUNNER)

$(DOCS_RUNNER): $(DOCS_SRCS) $(IT2_STAMP) $(LCM_PY_STAMP)
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'cd $(abspath .) && exec $(abspath $(VENV_PY)) tests/docs/check_docs.py "$$@"' > $@
	@chmod +x $@
