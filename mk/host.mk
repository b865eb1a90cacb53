# Host binding of the HAL (hal/host/*.c, LCM in lockstep) and the LCM C
# codecs it uses, linked into build/host/it2nav for `it2nav run`. After
# lcm.mk (the LCM variables) and cli.mk (CLI_CFLAGS, CLI_LDLIBS). The
# messages' HMAC-SHA-256 tags are OpenSSL's libcrypto (Debian libssl-dev,
# scripts/deps.sh's test group): only here and in it2sim's LCM link, never in
# hal/inproc, the simulator's library or the learning environment.

HOSTHAL_SRCS := $(sort $(wildcard hal/host/*.c))
HOSTHAL_OBJS := $(HOSTHAL_SRCS:%.c=$(HOST)/obj/%.o)
LCM_C_OBJS   := $(LCM_C_SRCS:$(LCM_C_DIR)/%.c=$(HOST)/obj/gen/c/%.o)
HOSTHAL_CFLAGS := $(HOST_C11_CFLAGS) $(FW_INC) -Ihal/host -isystem $(LCM_C_DIR) $(LCM_CFLAGS)

$(HOSTHAL_OBJS): $(HOST)/obj/%.o: %.c $(LCM_C_HDRS) | $(LCM_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOSTHAL_CFLAGS) -MMD -MP -c $< -o $@

# Generated code: exempt from our warnings, but it must decode floats
# right, hence LCM_CFLAGS (-fno-strict-aliasing).
$(HOST)/obj/gen/c/%.o: $(HOST)/gen/c/%.c $(LCM_C_HDRS)
	@mkdir -p $(@D)
	$(CC) $(GEN_C11_CFLAGS) -I$(LCM_C_DIR) $(LCM_CFLAGS) -c $< -o $@

CLI_CFLAGS += -Ihal/host
HOSTHAL_LIBS := -lcrypto
CLI_LDLIBS += $(HOSTHAL_OBJS) $(LCM_C_OBJS) $(LCM_LIBS) $(HOSTHAL_LIBS)
$(HOST)/it2nav: $(HOSTHAL_OBJS) $(LCM_C_OBJS)
