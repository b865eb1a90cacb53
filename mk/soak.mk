# `make soak`: one long run of it2sim and it2nav (at least a million
# control steps, episodes of 100 steps), the memory of both processes at
# its start and end, the saved parameters checked finite; a summary line
# and build/soak/soak.json (it2 soak; docs/reliability.md, "Soak").
# Minutes, not seconds: never part of `make test`. After sim (SIM).

SOAK_DIR   := $(BUILD)/soak
SOAK_STEPS ?= 1000000

.PHONY: soak
soak: $(SIM) $(HOST)/it2nav $(IT2_STAMP) lcm-net ## one run of 1,000,000 control steps: memory flat, parameters finite
	@$(IT2) soak --sim $(SIM) --ctl $(HOST)/it2nav --steps $(SOAK_STEPS) --out $(SOAK_DIR)
