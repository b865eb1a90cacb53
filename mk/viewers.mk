# Runs in the standard viewers (docs/viewers.md): an LCM log to Foxglove's
# MCAP and to a ROS 2 bag (it2 mcap), a run live in Foxglove over its
# WebSocket protocol (it2 foxglove), and their suite: the mcap extra of
# it2lab (mk/it2.mk). After viz (LOG, MAP, VIZ_URL).
#
#   make mcap LOG=build/log/run.lcmlog   LOG.mcap and the ROS 2 bag LOG.ros2/
#   make foxglove [MAP=] [LCM_URL=]      serve a running or replayed run on ws://127.0.0.1:8765

VIEWERS_STAMP  := $(IT2_STAMP)
VIEWERS_RUNNER := $(HOST)/tests/viewers-tests
VIEWERS_SRCS   := $(sort $(wildcard tests/viewers/*.py) tools/it2lab/mcap_export.py \
                  tools/it2lab/foxglove_live.py)
FOXGLOVE_PORT  ?= 8765

.PHONY: mcap foxglove viewers-py

viewers-py: $(VIEWERS_STAMP) ## mcap, foxglove-sdk and rosbags (the mcap extra) into build/venv

mcap: $(VIEWERS_STAMP) $(LCM_PY_STAMP) ## LOG= as Foxglove MCAP (LOG.mcap) and a ROS 2 bag (LOG.ros2/)
	@rm -rf $(basename $(LOG)).ros2
	@$(IT2) mcap $(LOG) \
	  --out $(basename $(LOG)).mcap --ros2 $(basename $(LOG)).ros2

foxglove: $(VIEWERS_STAMP) $(LCM_PY_STAMP) lcm-net ## serve a running or replayed run to Foxglove on ws://127.0.0.1:8765 (MAP= LCM_URL=)
	@$(IT2) foxglove --map $(MAP) \
	  --lcm '$(VIZ_URL)' --port $(FOXGLOVE_PORT)

TESTS_SIL += $(VIEWERS_RUNNER)

$(VIEWERS_RUNNER): $(VIEWERS_SRCS) $(VIEWERS_STAMP) $(SIM) $(HOST)/it2nav $(VIZ_RECORD) \
                   $(LCM_PY_STAMP) | lcm-net
	@mkdir -p $(@D)
	@printf '%s\n' '#!/bin/sh' \
	  'IT2_BUILD=$(abspath $(HOST)) IT2_LCM_PY=$(abspath $(LCM_PY_DIR)) \' \
	  '  exec $(abspath $(VENV_PY)) $(abspath tests/viewers/run_viewers.py) "$$@"' > $@
	@chmod +x $@
