# The Box2D simulator (sim/, C++17) and its software-in-the-loop tests.

# The core (everything but the program and its LCM link) is the library
# build/host/libit2sim.a behind sim/include/it2sim.h; it2sim is that
# library plus main.cpp and link.cpp. Nothing is built twice. Only the
# program links libcrypto (the messages' HMAC-SHA-256 tags, link.cpp): the
# library, and so hal/inproc and env/, do not.
SIM       := $(HOST)/it2sim
SIM_LIB   := $(HOST)/libit2sim.a
SIM_SRCS  := $(sort $(wildcard sim/*.cpp))
SIM_PROG_SRCS := sim/main.cpp sim/link.cpp
SIM_CORE_SRCS := $(filter-out $(SIM_PROG_SRCS),$(SIM_SRCS))
SIM_CORE_OBJS := $(SIM_CORE_SRCS:%.cpp=$(HOST)/obj/%.o)
SIM_OBJS  := $(SIM_SRCS:%.cpp=$(HOST)/obj/%.o)
# What a program linking the library also links (the library is C++).
SIM_LIB_LIBS := -lbox2d -lstdc++ -lm
# LCM_CXXFLAGS (mk/lcm.mk): the generated headers -isystem, and
# -fno-strict-aliasing, which lcm_coretypes.h needs to decode floats.
SIM_CXXFLAGS := $(HOST_CXXFLAGS) -Ihal/include $(VERSION_INC) $(LCM_CXXFLAGS)
SIM_LIBS  := $(LCM_LIBS) -lbox2d -lz -lcrypto

SIL_RUNNER := $(HOST)/tests/sil-tests
SIL_SRCS   := $(sort $(wildcard tests/sil/*.py))

TESTS_SIL += $(SIL_RUNNER)

.PHONY: sim sim-bench

sim: $(SIM) ## build the simulator build/host/it2sim
host: $(SIM)

$(HOST)/obj/sim/%.o: sim/%.cpp $(LCM_CPP_HDRS) mk/sim.mk
	@mkdir -p $(@D)
	$(CXX) $(SIM_CXXFLAGS) -MMD -MP -c $< -o $@

$(SIM_LIB): $(SIM_CORE_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(SIM): $(SIM_PROG_SRCS:%.cpp=$(HOST)/obj/%.o) $(SIM_LIB)
	@mkdir -p $(@D)
	$(CXX) $^ -o $@ $(SIM_LIBS)

# The SIL suite as one executable for scripts/run-tests (it prints CMocka-like
# summary lines, so each case counts). Paths are baked in at build time.
$(SIL_RUNNER): $(SIL_SRCS) $(SIM) $(HOST)/it2nav $(LCM_PY_STAMP) $(IT2_STAMP) | lcm-net
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'IT2SIM=$(abspath $(SIM)) IT2NAV_BIN=$(abspath $(HOST)/it2nav) PYTHONPATH=$(abspath $(LCM_PY_DIR)) \' \
	  '  exec $(abspath $(VENV_PY)) $(abspath tests/sil/run_sil.py) "$$@"' > $@
	@chmod +x $@

sim-bench: $(SIM) $(LCM_PY_STAMP) $(IT2_STAMP) lcm-net ## steps/s of it2sim against a trivial responder
	@PYTHONPATH=$(LCM_PY_DIR) $(VENV_PY) tests/sil/bench.py --sim $(SIM)
