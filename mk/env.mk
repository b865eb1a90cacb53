# The learning environment (env/it2env.c, docs/gym.md): the simulator
# library and the firmware's reward, shield and drive in one shared object,
# build/host/libit2env.so, which tools/it2lab/gym.py loads with ctypes.
# A shared object needs position-independent code: the firmware and the
# simulator core are compiled once more for it, under build/host/pic/
# (the executables keep their own objects, and their speed).

ENV_LIB  := $(HOST)/libit2env.so
PIC      := $(HOST)/pic
ENV_SRCS := $(sort $(wildcard env/*.c))
# The firmware as an archive, so only what the environment calls is
# linked (not the control loop, which would need a HAL).
ENV_FW_LIB := $(PIC)/libit2fw.a
ENV_PIC_OBJS := $(ENV_SRCS:%.c=$(PIC)/%.o) $(SIM_CORE_SRCS:%.cpp=$(PIC)/%.o)

.PHONY: env
env: $(ENV_LIB) ## build the learning environment's library build/host/libit2env.so
host: $(ENV_LIB)

$(PIC)/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(FW_WARN) -fPIC -MMD -MP -c $< -o $@

$(PIC)/env/%.o: env/%.c
	@mkdir -p $(@D)
	$(CC) $(HOST_C11_CFLAGS) $(FW_INC) -Isim/include -fPIC -MMD -MP -c $< -o $@

$(PIC)/sim/%.o: sim/%.cpp $(LCM_CPP_HDRS)
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -fPIC -MMD -MP -c $< -o $@

$(ENV_FW_LIB): $(FW_SRCS:%.c=$(PIC)/%.o)
	rm -f $@ && $(AR) rcs $@ $^

# --no-undefined: a symbol missing here would fail only when Python loads it.
$(ENV_LIB): $(ENV_PIC_OBJS) $(ENV_FW_LIB)
	@mkdir -p $(@D)
	$(CXX) -shared -Wl,--no-undefined -Wl,--exclude-libs,ALL $(ENV_PIC_OBJS) $(ENV_FW_LIB) -o $@ -lbox2d -lpthread -lm

# The C API's suite (tests/env/test_env.c): the SIL tier (it needs Box2D),
# and the sanitized build's only run of the environment (mk/asan.mk).
ENV_TEST := $(HOST)/tests/test_env
TESTS_SIL += $(ENV_TEST)

$(ENV_TEST): tests/env/test_env.c $(ENV_PIC_OBJS) $(ENV_FW_LIB)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -Ienv -DTEST_MAP='"$(abspath maps/default.json)"' $< $(ENV_PIC_OBJS) \
	  $(ENV_FW_LIB) -o $@ -lcmocka -lbox2d -lpthread -lstdc++ -lm
