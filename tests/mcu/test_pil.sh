#!/usr/bin/env bash
# Processor in the loop, as a test (eight tests for scripts/run-tests): the
# firmware in QEMU and the host controller, each against the simulator on
# tests/mcu/maps/pil-room.json (seed 3, 3 training episodes and the greedy
# one: 683 steps, a collision, then goals), give the same episodes and
# the same greedy run; and still do with line faults injected on the UART
# (a bit flipped in every 60th frame, every 60th command lost), which the
# firmware must drop, count and recover from through the repeats, while
# it stores its parameters after every episode (--save-params). That run
# sends everything on the UART (--link uart); the others send the
# bridge's messages as Ethernet packets (it2 pil's default), the same
# bytes. Third,
# the image whose 50th step of episode 1 hangs ($IT2_HANG_ELF,
# tests/mcu/hang_hook.c), storing its parameters after every episode:
# the watchdog resets it, it resumes the run from the stored copy of the
# first episode, and the run goes on to its end (the simulator waits 60 s
# for a command, not 5: the reset takes 1 s of the board's time, several
# of QEMU's under -icount).
# Then a policy trained on the host deployed on the MCU: the host run's
# params.bin uploaded (--params-in), its greedy run alone (--episodes 0)
# equal to the host's greedy run of the same file; and the same file with
# one byte flipped refused by the firmware: one line, exit status 1, no
# command but the stop, the refusal in BYE. Last, the image whose 40th
# control step loses the power ($IT2_POWER_ELF, tests/mcu/power_hook.c:
# .noinit cleared, the core reset) deploying the same file: it comes back
# with nothing to resume and says HELLO, the bridge uploads the file and
# sends CONFIG again, and the greedy run follows the host's path step for
# step (it learns nothing, so the same parameters give the same commands;
# only the reward of the first step after the restart differs). And the
# image's other network, StreamQ (--algo stream-q): its run equals the
# host's as IT2FNN-Q's does. And a map that needs a detour, at the
# defaults: a policy trained on the host on maps/u-trap.json (10
# episodes, seed 1) driven greedy by the MCU leaves the U and reaches the
# goal, step for step as the host does; the detour layer (on by default)
# decides there, on the MCU as on the host.
#   IT2_HANG_ELF=ELF test_pil.sh PIL-COMMAND...   (it2 pil with its --python --elf --qemu)
set -u
it2=build/venv/bin/it2     # `make it2`; the tests run from the checkout
out=$(mktemp -d "${TMPDIR:-/tmp}/it2-test-pil.XXXXXX")
trap 'rm -rf "$out"' EXIT
map=tests/mcu/maps/pil-room.json
run=0 failed=0 names=()

check() { # name, then the command
  local name=$1; shift
  echo "[ RUN      ] $name"
  run=$((run + 1))
  if "$@"; then echo "[       OK ] $name"; else echo "[  FAILED  ] $name"; failed=$((failed + 1)); names+=("$name"); fi
}

faults_counted() { # the firmware saw the flipped frames and answered repeats from its cache
  python3 - "$out/faults/mcu.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m, b = s["mcu"], s["bridge"]
print(f"  injected {b['injected_tx']} flipped frames, {b['injected_rx']} lost commands; "
      f"firmware: {m['corrupt']} corrupt, {m['repeats']} repeats")
print(f"  parameters stored: result {m['params']}")
sys.exit(0 if b["injected_tx"] > 0 and m["corrupt"] >= b["injected_tx"] and
         m["repeats"] >= b["injected_rx"] > 0 and m["params"] == 0 else 1)
PY
}

reset_and_resumed() { # the hanging image: reset, resumed, and the run finished
  env "$@" --elf "$IT2_HANG_ELF" --map "$map" --episodes 3 --seed 3 --out "$out/hang" --quiet \
    --save-params --peer-timeout 60 2> "$out/hang.err" || { cat "$out/hang.err"; return 1; }
  grep 'mcu: reset' "$out/hang.err"
  grep -q 'mcu: reset by the watchdog: run resumed; parameters load result (0)' "$out/hang.err" ||
    { echo "no resumed run with its parameters loaded:"; cat "$out/hang.err"; return 1; }
  python3 - "$out/hang/result.json" "$out/hang/mcu.json" <<'PY'
import json, sys
r, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
m = s["mcu"]
print(f"  episodes {[(e['steps'], e['outcome']) for e in r['episodes']]}, greedy run "
      f"{r['eval']['outcome']} in {r['eval']['steps']} steps; after the reset the firmware "
      f"answered {m['frames']} frames and {m['repeats']} repeats, {m['updates']} updates, "
      f"stack {m['stack_bytes']} B, stored: {m['params']}")
sys.exit(0 if len(r["episodes"]) == 3 and r["eval"] and m["result"] == 0 and m["params"] == 0
         and m["updates"] > 0 else 1)
PY
}

deployed_run() { # the host's params.bin, greedy, on the MCU and on the host
  env "$@" --map "$map" --episodes 0 --seed 3 --params-in "$out/sil/params.bin" --out "$out/deploy" \
    --quiet --compare "$out/sil0/result.json" || return 1
  python3 - "$out/deploy/mcu.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m, b = s["mcu"], s["bridge"]
print(f"  uploaded in {b['params_pieces']} pieces; firmware: params {m['params']}, "
      f"{m['frames']} frames, {m['updates']} updates")
sys.exit(0 if m["params"] == 0 and m["updates"] == 0 and b["uploads"] == 1 else 1)
PY
}

damaged_params_refused() { # one byte flipped: refused on one line, nothing run
  python3 - "$out/sil/params.bin" "$out/damaged.bin" <<'PY'
import sys
b = bytearray(open(sys.argv[1], "rb").read())
b[len(b) // 2] ^= 0x10
open(sys.argv[2], "wb").write(b)
PY
  if env "$@" --map "$map" --episodes 0 --seed 3 --params-in "$out/damaged.bin" --out "$out/damaged" \
      --quiet 2> "$out/damaged.err"; then
    echo "  the damaged file was run"; return 1
  fi
  cat "$out/damaged.err"
  [ "$(grep -c . "$out/damaged.err")" -eq 1 ] || { echo "  not one line"; return 1; }
  grep -q 'refused the parameters in .*damaged.bin: damaged: its CRC or header does not check' \
    "$out/damaged.err" || return 1
  python3 - "$out/damaged/mcu.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m, b = s["mcu"], s["bridge"]
print(f"  firmware: result {m['result']}, params {m['params']}, {m['frames']} frames; "
      f"bridge: {b['commands_out']} commands, {b['stops']} stops")
sys.exit(0 if m["result"] == m["params"] == -84 and m["frames"] == 0 and b["commands_out"] == 0
         and b["stops"] >= 1 else 1)
PY
}

power_lost_in_a_deployed_run() { # the bridge configures it again; the run goes on the same
  # The simulator waits 60 s for a command (the restart and the upload
  # take seconds of a loaded machine); so does the host run it is held to.
  "$it2" run --map "$map" --algo it2fnn-q --episodes 0 --seed 3 --params-in "$out/sil/params.bin" \
    --peer-timeout 60 --out "$out/sil0p" --quiet || return 1
  env "$@" --elf "$IT2_POWER_ELF" --map "$map" --episodes 0 --seed 3 --params-in "$out/sil/params.bin" \
    --out "$out/power" --quiet --peer-timeout 60 2> "$out/power.err" ||
    { cat "$out/power.err"; return 1; }
  grep 'started again' "$out/power.err" || { echo "  no restart seen:"; cat "$out/power.err"; return 1; }
  # The same path, steps, outcome and clearance; the reward of one step
  # differs: the first frame after the restart follows none the firmware
  # saw, so it starts afresh (reward 0, it2_app.c) where the host went on.
  python3 - "$out/power/mcu.json" "$out/power/result.json" "$out/sil0p/result.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m, b = s["mcu"], s["bridge"]
mcu, host = (json.load(open(f))["eval"] for f in sys.argv[2:4])
same = [k for k in host if k != "reward" and host[k] == mcu[k]]
print(f"  bridge: {b['restarts']} restart, {b['uploads']} uploads; after it the firmware answered "
      f"{m['frames']} frames and {m['repeats']} repeats, params {m['params']}; greedy run equal in "
      f"{', '.join(same)}; reward {mcu['reward']} against the host's {host['reward']}")
sys.exit(0 if b["restarts"] == 1 and b["uploads"] == 2 and m["result"] == 0 and m["params"] == 0
         and len(same) == len(host) - 1 and m["frames"] < mcu["steps"] else 1)
PY
}

u_trap_greedy_run() { # the defaults on a trap map: out of the U on the MCU as on the host
  local trap=maps/u-trap.json
  "$it2" run --map "$trap" --algo it2fnn-q --episodes 10 --seed 1 --out "$out/trap-sil" --quiet ||
    return 1
  "$it2" run --map "$trap" --algo it2fnn-q --episodes 0 --seed 1 --params-in "$out/trap-sil/params.bin" \
    --out "$out/trap-sil0" --quiet || return 1
  env "$@" --map "$trap" --episodes 0 --seed 1 --params-in "$out/trap-sil/params.bin" \
    --out "$out/trap-pil" --quiet --compare "$out/trap-sil0/result.json" || return 1
  python3 - "$out/trap-pil/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
ev = r["eval"]
left_band = any(y > 7.2 or y < 2.8 for _, y in ev["path"])  # the arms lie at y 3.0 and 7.0
print(f"  MCU greedy: {ev['outcome']} in {ev['steps']} steps, path {ev['path_length_m']} m; "
      f"detour.stall_steps {r['config']['controller']['detour.stall_steps']}; left the U's band: {left_band}")
sys.exit(0 if ev["outcome"] == "goal" and left_band else 1)
PY
}

stream_q_run() { # the same room, StreamQ on both
  "$it2" run --map "$map" --algo stream-q --episodes 3 --seed 3 --out "$out/sq-sil" --quiet ||
    return 1
  env "$@" --algo stream-q --map "$map" --episodes 3 --seed 3 --out "$out/sq-pil" --quiet \
    --compare "$out/sq-sil/result.json"
}

echo "[==========] Running 8 test(s)."
if ! "$it2" run --map "$map" --algo it2fnn-q --episodes 3 --seed 3 --out "$out/sil" --quiet ||
   ! "$it2" run --map "$map" --algo it2fnn-q --episodes 0 --seed 3 \
       --params-in "$out/sil/params.bin" --out "$out/sil0" --quiet; then
  echo "error: the host run failed" >&2; exit 1
fi
check mcu_run_equals_host_run \
  env "$@" --map "$map" --episodes 3 --seed 3 --out "$out/pil" --quiet --compare "$out/sil/result.json"
faulty_run() { # over the UART alone: the other runs' messages come as Ethernet packets
  env "$@" --map "$map" --episodes 3 --seed 3 --out "$out/faults" --quiet --link uart \
    --corrupt-every 60 --save-params --compare "$out/sil/result.json" && faults_counted
}
check mcu_run_with_line_faults_equals_host_run faulty_run "$@"
check mcu_reset_by_the_watchdog_resumes_and_the_run_goes_on reset_and_resumed "$@"
check mcu_runs_a_host_trained_policy_as_the_host_does deployed_run "$@"
check mcu_refuses_a_damaged_params_file_on_one_line damaged_params_refused "$@"
check mcu_power_lost_in_a_deployed_run_is_configured_again_and_equals_host power_lost_in_a_deployed_run "$@"
check mcu_stream_q_run_equals_host_run stream_q_run "$@"
check mcu_greedy_run_at_the_defaults_leaves_the_u_trap_as_the_host_does u_trap_greedy_run "$@"
echo "[==========] $run test(s) run."
echo "[  PASSED  ] $((run - failed)) test(s)."
if [ "$failed" -gt 0 ]; then
  echo "[  FAILED  ] $failed test(s), listed below:"
  for n in "${names[@]}"; do echo "[  FAILED  ] $n"; done
  exit 1
fi
