# Host binding of the HAL (hal/host/*.c, LCM in lockstep) and the LCM C
# codecs it uses, linked into build/host/it2nav for `it2nav run`.

HOSTHAL_SRCS := $(sort $(wildcard hal/host/*.c))
HOSTHAL_OBJS := $(HOSTHAL_SRCS:%.c=$(HOST)/obj/%.o)
LCM_C_OBJS   = $(LCM_C_SRCS:$(LCM_C_DIR)/%.c=$(HOST)/obj/gen/c/%.o)
HOSTHAL_CFLAGS = -std=c11 -O2 -g -Wall -Wextra -Werror -ffp-contract=off \
                  $(FW_INC) -Ihal/host -isystem $(LCM_C_DIR) $(LCM_CFLAGS)

# Recursive variables and secondary expansion: lcm.mk, included after this
# file, defines the LCM ones.
.SECONDEXPANSION:
$(HOSTHAL_OBJS): $(HOST)/obj/%.o: %.c $$(LCM_C_HDRS) | $$(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOSTHAL_CFLAGS) -MMD -MP -c $< -o $@

# Generated code: exempt from our warnings, but it must decode floats
# right, hence LCM_CFLAGS (-fno-strict-aliasing).
$(HOST)/obj/gen/c/%.o: $(HOST)/gen/c/%.c $$(LCM_C_HDRS)
	@mkdir -p $(@D)
	$(CC) -std=c11 -O2 -g -w -I$(LCM_C_DIR) $(LCM_CFLAGS) -c $< -o $@

CLI_CFLAGS += -Ihal/host
CLI_LDLIBS += $(HOSTHAL_OBJS) $(LCM_C_OBJS) $(LCM_LIBS)
$(HOST)/it2nav: $(HOSTHAL_OBJS) $$(LCM_C_OBJS)
