# `make test-asan`: the unit and SIL tiers (the CMocka suites, the network
# variant builds, the host tests of hal/mcu, the simulator, it2nav and
# it2-record, and the Python suites that run them) built with gcc's
# AddressSanitizer and UndefinedBehaviorSanitizer into build/asan/, and
# run there; ends with "N passed, N failed" (docs/reliability.md,
# "Fuzzing and sanitizers").
#
# It is the same build as `make test`, with SAN_FLAGS (the Makefile's flag
# section) on every host compile and link: OPT_FLAGS, FP_FLAGS
# (-ffp-contract=off) and the rest stay as they are. The venv is shared
# with build/ (it holds no compiled code of ours). The MCU tier is not
# built: its images are the cross compiler's, without sanitizers; the
# host-side tests of hal/mcu are in the unit tier. The fuzz smoke runs are
# left out (mk/fuzz.mk): they are sanitized builds already.
#
# Every sanitizer report is fatal (-fno-sanitize-recover=all, leaks
# included): the test that hit it fails, its log under
# build/asan/host/test-logs/ has the report. One check is left out:
# gcc 12's -fsanitize=vptr (in -fsanitize=undefined for C++) miscompiles
# the call through a pointer to member in LCM's own lcm-cpp-impl.hpp
# (LCMMHUntypedSubscription::cb_func, which the simulator's Link uses):
# its dynamic-type check loads a vptr through a null register, so every
# message the simulator received crashed it, reported first as `member
# access within null pointer`. The Python tools run the sanitized
# programs: the runners have their paths, it2 and the viz kit
# IT2_BUILD.

ASAN_BUILD := build/asan
# Left out: the Gymnasium suite loads libit2env.so into a Python that is not
# sanitized, which ASan's runtime refuses (it must be loaded first); the
# environment's C code runs sanitized in test_env (SIL tier) instead.
ASAN_SKIP  = $(GYM_RUNNER)
ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all \
              -fno-omit-frame-pointer
ASAN_ENV   := ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1 \
              UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
              IT2_BUILD=$(abspath $(HOST))

.PHONY: test-asan asan-tests

# Objects do not depend on flags: other sanitizer flags, a build afresh.
test-asan: deps-unit deps-sil ## the unit and SIL tiers built with ASan and UBSan (gcc) in build/asan/; ends with "N passed, N failed"
	@mkdir -p $(ASAN_BUILD) && echo '$(ASAN_FLAGS)' | cmp -s - $(ASAN_BUILD)/.san-flags || \
	  { rm -rf $(ASAN_BUILD)/host && echo '$(ASAN_FLAGS)' > $(ASAN_BUILD)/.san-flags; }
	@$(MAKE) --no-print-directory it2
	@$(MAKE) --no-print-directory BUILD=$(ASAN_BUILD) VENV=$(VENV) SAN_FLAGS='$(ASAN_FLAGS)' asan-tests

# Run by test-asan in its own build (BUILD, SAN_FLAGS given).
asan-tests:
	@[ -n "$(strip $(SAN_FLAGS))" ] || { echo "error: asan-tests: run 'make test-asan'" >&2; exit 2; }
	@$(MAKE) --no-print-directory test-build-unit test-build-sil
	@$(ASAN_ENV) $(RUN_TESTS) $(TESTS_UNIT) $(filter-out $(ASAN_SKIP),$(TESTS_SIL))
