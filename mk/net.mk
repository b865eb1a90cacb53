# The network tests again under other compile-time configurations of
# it2_config.h, so that every option of firmware/net is built with the
# firmware warnings and tested, not only the default:
#   mcu   the microcontroller's 8-bit sort order (KM_MAX_RULES 255), its
#         images' EIASC alone (KM_WITH_ITERATIVE 0) and the 3-set type-1
#         control (FNN_SETS 3, 81 rules);
#   diag  both rule bases diagonal (3 rules each).
# Each variant compiles firmware/net, firmware/km and the math and PRNG of
# firmware/common with its flags into build/host/variants/<v>/libnet.a.

NET_VARIANTS    := mcu diag
NET_FLAGS_mcu   := -DKM_MAX_RULES=255 -DFNN_SETS=3 -DKM_WITH_ITERATIVE=0
NET_FLAGS_diag  := -DKM_MAX_RULES=255 -DFNN_SETS=3 \
                   -DIT2_RULE_BASE=IT2_RULES_DIAGONAL \
                   -DFNN_RULE_BASE=IT2_RULES_DIAGONAL
NET_VAR_TESTS   := $(basename $(notdir $(wildcard tests/unit/test_it2fnn.c tests/unit/test_fnn.c)))
NET_VAR_FW_SRCS := $(sort $(wildcard firmware/net/*.c firmware/km/*.c)) \
                   firmware/common/it2_math.c firmware/common/it2_rng.c
NET_VAR_DIR     := $(HOST)/variants

# $(1): variant name
define NET_VARIANT
NET_OBJS_$(1) := $$(NET_VAR_FW_SRCS:%.c=$(NET_VAR_DIR)/$(1)/obj/%.o)
NET_LIB_$(1)  := $(NET_VAR_DIR)/$(1)/libnet.a

# mk/net.mk too: a variant's flags are here.
$(NET_VAR_DIR)/$(1)/obj/firmware/%.o: firmware/%.c mk/net.mk
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_CFLAGS) $$(FW_WARN) $$(NET_FLAGS_$(1)) -MMD -MP -c $$< -o $$@

$(NET_VAR_DIR)/$(1)/obj/tests/%.o: tests/%.c mk/net.mk
	@mkdir -p $$(@D)
	$$(CC) $$(TEST_CFLAGS) $$(NET_FLAGS_$(1)) -MMD -MP -c $$< -o $$@

$$(NET_LIB_$(1)): $$(NET_OBJS_$(1))
	rm -f $$@ && $$(AR) rcs $$@ $$^

$(NET_VAR_DIR)/bin/%_$(1): $(NET_VAR_DIR)/$(1)/obj/tests/unit/%.o \
    $(NET_VAR_DIR)/$(1)/obj/tests/unit/support/net_fd.o \
    $(NET_VAR_DIR)/$(1)/obj/tests/unit/support/model_checks.o $$(NET_LIB_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$^ -o $$@ -lcmocka -lm

NET_VAR_BINS += $$(NET_VAR_TESTS:%=$(NET_VAR_DIR)/bin/%_$(1))
NET_VAR_OBJS += $$(NET_OBJS_$(1)) \
                $(NET_VAR_DIR)/$(1)/obj/tests/unit/support/net_fd.o \
                $(NET_VAR_DIR)/$(1)/obj/tests/unit/support/model_checks.o \
                $$(NET_VAR_TESTS:%=$(NET_VAR_DIR)/$(1)/obj/tests/unit/%.o)
endef

$(foreach v,$(NET_VARIANTS),$(eval $(call NET_VARIANT,$(v))))

TESTS_UNIT += $(NET_VAR_BINS)
