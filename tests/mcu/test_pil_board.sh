#!/usr/bin/env bash
# Processor in the loop on a board other than the default (three tests
# for scripts/run-tests): the firmware of BOARD in QEMU and the host
# controller, each against the simulator on tests/mcu/maps/pil-room.json
# (seed 3, 3 training episodes and the greedy one), give the same
# episodes and greedy run, with the parameters stored after every
# episode (--save-params: the board's parameter slots) and line faults
# injected (--corrupt-every 60: a bit flipped in every 60th frame to the
# firmware, every 60th answer lost), which the firmware drops, counts and
# recovers from through the repeats; a host-trained
# policy uploaded to those slots (--params-in, --episodes 0) runs its
# greedy run as the host does; and StreamQ's run equals the host's.
#   test_pil_board.sh BOARD PIL-COMMAND...   (it2 pil with its --python --elf --qemu --link)
set -u
it2=build/venv/bin/it2     # `make it2`; the tests run from the checkout
board=$1; shift
out=$(mktemp -d "${TMPDIR:-/tmp}/it2-test-pil-$board.XXXXXX")
trap 'rm -rf "$out"' EXIT
map=tests/mcu/maps/pil-room.json
run=0 failed=0 names=()

check() { # name, then the command
  local name=$1; shift
  echo "[ RUN      ] $name"
  run=$((run + 1))
  if "$@"; then echo "[       OK ] $name"; else echo "[  FAILED  ] $name"; failed=$((failed + 1)); names+=("$name"); fi
}

stored_run() { # parameters stored, line faults: the run the host's
  env "$@" --map "$map" --episodes 3 --seed 3 --out "$out/pil" --quiet --save-params \
    --corrupt-every 60 --compare "$out/sil/result.json" || return 1
  python3 - "$out/pil/mcu.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m, b = s["mcu"], s["bridge"]
print(f"  injected {b['injected_tx']} flipped frames, {b['injected_rx']} lost answers; firmware: "
      f"{m['frames']} frames, {m['corrupt']} corrupt, {m['repeats']} repeats, {m['updates']} updates, "
      f"stack {m['stack_bytes']} B, longest step {m['step_ticks_max']} ticks at {m['clock_hz']} Hz, "
      f"stored: {m['params']}")
sys.exit(0 if m["result"] == 0 and m["params"] == 0 and m["updates"] > 0 and b["injected_tx"] > 0
         and m["corrupt"] >= b["injected_tx"] and m["repeats"] >= b["injected_rx"] > 0 else 1)
PY
}

deployed_run() { # the host's params.bin, greedy, on the board and on the host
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

stream_q_run() {
  "$it2" run --map "$map" --algo stream-q --episodes 3 --seed 3 --out "$out/sq-sil" --quiet ||
    return 1
  env "$@" --algo stream-q --map "$map" --episodes 3 --seed 3 --out "$out/sq-pil" --quiet \
    --compare "$out/sq-sil/result.json"
}

echo "[==========] Running 3 test(s)."
if ! "$it2" run --map "$map" --algo it2fnn-q --episodes 3 --seed 3 --out "$out/sil" --quiet ||
   ! "$it2" run --map "$map" --algo it2fnn-q --episodes 0 --seed 3 \
       --params-in "$out/sil/params.bin" --out "$out/sil0" --quiet; then
  echo "error: the host run failed" >&2; exit 1
fi
check "${board}_run_with_line_faults_storing_its_parameters_equals_host_run" stored_run "$@"
check "${board}_runs_a_host_trained_policy_as_the_host_does" deployed_run "$@"
check "${board}_stream_q_run_equals_host_run" stream_q_run "$@"
echo "[==========] $run test(s) run."
echo "[  PASSED  ] $((run - failed)) test(s)."
if [ "$failed" -gt 0 ]; then
  echo "[  FAILED  ] $failed test(s), listed below:"
  for n in "${names[@]}"; do echo "[  FAILED  ] $n"; done
  exit 1
fi
