#!/usr/bin/env bash
# Processor in the loop, as a test (two tests for tools/run-tests): the
# firmware in QEMU and the host controller, each against the simulator on
# tests/mcu/maps/pil-room.json (seed 3, 3 training episodes and the greedy
# one: 683 steps, a collision, then goals), give the same episodes and
# the same greedy run; and still do with line faults injected on the UART
# (a bit flipped in every 60th frame, every 60th command lost), which the
# firmware must drop, count and recover from through the repeats.
#   test_pil.sh PIL-COMMAND...   (tools/pil with its --python --elf --qemu)
set -u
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
sys.exit(0 if b["injected_tx"] > 0 and m["corrupt"] >= b["injected_tx"] and
         m["repeats"] >= b["injected_rx"] > 0 else 1)
PY
}

echo "[==========] Running 2 test(s)."
if ! tools/experiment --map "$map" --algo it2fnn-q --episodes 3 --seed 3 --out "$out/sil" --quiet; then
  echo "error: the host run failed" >&2; exit 1
fi
check mcu_run_equals_host_run \
  env "$@" --map "$map" --episodes 3 --seed 3 --out "$out/pil" --quiet --compare "$out/sil/result.json"
faulty_run() {
  env "$@" --map "$map" --episodes 3 --seed 3 --out "$out/faults" --quiet \
    --corrupt-every 60 --compare "$out/sil/result.json" && faults_counted
}
check mcu_run_with_line_faults_equals_host_run faulty_run "$@"
echo "[==========] $run test(s) run."
echo "[  PASSED  ] $((run - failed)) test(s)."
if [ "$failed" -gt 0 ]; then
  echo "[  FAILED  ] $failed test(s), listed below:"
  for n in "${names[@]}"; do echo "[  FAILED  ] $n"; done
  exit 1
fi
