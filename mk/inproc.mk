# The in-process binding of the HAL (hal/inproc) and build/host/it2inproc:
# the firmware, the controller's command line (its options, parameters and
# counters) and the simulator library in one program. After cli, host and
# sim (their objects and the library).

INPROC      := $(HOST)/it2inproc
INPROC_SRCS := $(sort $(wildcard hal/inproc/*.c))
INPROC_OBJS := $(INPROC_SRCS:%.c=$(HOST)/obj/%.o)
INPROC_CFLAGS := $(HOST_C11_CFLAGS) $(FW_INC) -Ihal/host -Ihal/host/cli -Isim/include
# Of the controller's host side, what is not LCM.
INPROC_HOST_OBJS := $(addprefix $(HOST)/obj/hal/host/,hal_host_store.o hal_host_params.o \
                    cli/run_options.o cli/run_app.o)

.PHONY: inproc
inproc: $(INPROC) ## build the one-process run build/host/it2inproc (firmware + simulator library)
host: $(INPROC)

$(INPROC_OBJS): $(HOST)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(INPROC_CFLAGS) -MMD -MP -c $< -o $@

$(INPROC): $(INPROC_OBJS) $(INPROC_HOST_OBJS) $(SIM_LIB) $(FW_LIB)
	@mkdir -p $(@D)
	$(CC) $^ -o $@ $(SIM_LIB_LIBS)

# The SIL suite runs both transports (tests/sil/ctl_cases.py).
$(SIL_RUNNER): $(INPROC)
