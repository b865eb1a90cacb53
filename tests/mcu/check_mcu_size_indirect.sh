#!/usr/bin/env bash
# it2 mcu size resolves indirect calls itself (address-taken functions of
# a pointer type the caller's unit has), so the stack figure does not hang
# on a list of static function names. Checked on planted images, where the
# deepest path goes through a function pointer:
#   - the static target is found and its frame counted;
#   - renamed, it is still found, and the figure is the same;
#   - a function of another type, address taken too, is not counted;
#   - a stale --indirect name, and an indirect call nobody names under
#     --no-auto, are errors that name the function, never a smaller figure;
# and on the image itself: the targets it finds, given back by name with
# --indirect, give the same figures.
#   check_mcu_size_indirect.sh MCU-SIZE-COMMAND...   (as mk/mcu.mk runs it)
set -u
work=$(mktemp -d "${TMPDIR:-/tmp}/it2-mcu-size.XXXXXX")
trap 'rm -rf "$work"' EXIT
run=0 failed=0 names=()

check() { # name, then the command
  local name=$1; shift
  echo "[ RUN      ] $name"
  run=$((run + 1))
  if "$@"; then echo "[       OK ] $name"; else echo "[  FAILED  ] $name"; failed=$((failed + 1)); names+=("$name"); fi
}

# The planted image: main calls it2_app_run (the control loop mcu-size
# looks for below main), which calls through struct ops (int (*)(int));
# table.c's static deep_target (600-byte frame) is the only such function.
# other.c's wide (void (*)(float), 1500 bytes) has its address taken too.
cat > "$work/ops.h" <<'EOF'
struct ops { int (*deep)(int); };
extern const struct ops planted_ops;
int it2_app_run(const struct ops *o, int x);
EOF
cat > "$work/app.c" <<'EOF'
#include "ops.h"
int main(void);
void Reset_Handler(void);
void SysTick_Handler(void);
__attribute__((noinline)) int it2_app_run(const struct ops *o, int x) { return o->deep(x) + 1; }
int main(void) { return it2_app_run(&planted_ops, 3); }
void SysTick_Handler(void) { }
void Reset_Handler(void) { main(); for (;;) { } }
EOF
cat > "$work/table.c" <<'EOF'
#include "ops.h"
static int deep_target(int x)
{
    volatile char buf[600];
    buf[x & 511] = 1;
    return buf[3];
}
const struct ops planted_ops = { deep_target };
EOF
cat > "$work/other.c" <<'EOF'
struct fops { void (*f)(float); };
static void wide(float v)
{
    volatile float buf[375];
    buf[0] = v;
    buf[374] = v;
}
const struct fops planted_fops = { wide };
EOF
cat > "$work/plant.ld" <<'EOF'
ENTRY(Reset_Handler)
MEMORY { FLASH (rx) : ORIGIN = 0, LENGTH = 64K  RAM (rw) : ORIGIN = 0x20000000, LENGTH = 64K }
SECTIONS {
  .text : { *(.text*) *(.rodata*) } > FLASH
  .data : { *(.data*) } > RAM AT > FLASH
  .bss : { *(.bss*) *(COMMON) } > RAM
  .stack (NOLOAD) : { . = ALIGN(8); . = . + 8192; } > RAM
}
EOF

cpu="-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"

# plant DIR [CFLAGS...]: build the planted image in DIR
plant() {
  local dir=$work/$1; shift
  mkdir -p "$dir"
  for f in app table other; do
    arm-none-eabi-gcc $cpu -O2 -g -ffunction-sections -fdata-sections \
      -fcallgraph-info=su "$@" -I"$work" -c "$work/$f.c" -o "$dir/$f.o" || return 1
  done
  arm-none-eabi-gcc $cpu -nostdlib -nostartfiles -T "$work/plant.ld" \
    -Wl,-Map="$dir/plant.map" "$dir/app.o" "$dir/table.o" "$dir/other.o" -o "$dir/plant.elf"
}

size() { # DIR [mcu-size options...]: mcu-size on a planted image
  local dir=$work/$1; shift
  build/venv/bin/it2 mcu size --elf "$dir/plant.elf" --ci-dir "$dir" "$@"
}

control() { # the control-step figure in mcu-size's report on stdin
  sed -n 's/^  stack, control step (static call graph) \([0-9]*\) B.*/\1/p'
}

found_and_counted() {
  local out n
  out=$(size plain) || { echo "mcu-size failed on the planted image"; return 1; }
  n=$(control <<<"$out")
  grep -qx '    it2_app_run -> table:deep_target' <<<"$out" ||
    { echo "deep_target not found as the target:"; echo "$out"; return 1; }
  [ -n "$n" ] && [ "$n" -ge 600 ] ||
    { echo "control step $n B: deep_target's 600-byte frame not counted"; echo "$out"; return 1; }
  echo "control step $n B through table:deep_target"
}

renamed_still_found() {
  local a b out
  a=$(size plain | control)
  out=$(size renamed) || { echo "mcu-size failed after the rename"; return 1; }
  b=$(control <<<"$out")
  grep -qx '    it2_app_run -> table:renamed_target' <<<"$out" ||
    { echo "renamed_target not found:"; echo "$out"; return 1; }
  [ -n "$a" ] && [ "$a" = "$b" ] || { echo "control step $a B, renamed $b B"; return 1; }
  echo "renamed: the same $b B"
}

other_type_not_counted() {
  local n
  n=$(size plain | control)
  size plain --print-indirect | grep -q wide && { echo "wide (another type) counted as a target"; return 1; }
  [ -n "$n" ] && [ "$n" -lt 1500 ] || { echo "control step $n B: wide's frame counted"; return 1; }
}

stale_name_fails() {
  local err rc
  err=$(size renamed --indirect it2_app_run=deep_target 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] && grep -q 'deep_target' <<<"$err" ||
    { echo "a stale --indirect name: exit $rc, '$err'"; return 1; }
  echo "$err"
  err=$(size plain --no-auto 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] && grep -q 'it2_app_run' <<<"$err" ||
    { echo "--no-auto with nothing named: exit $rc, '$err'"; return 1; }
  echo "$err"
}

# The image itself: what mcu-size finds, named back, gives the same figures.
image_named_back() {
  local map auto named
  map=$("$@" --print-indirect) || { echo "mcu-size --print-indirect failed"; return 1; }
  [ -n "$map" ] || { echo "no indirect call found in the image"; return 1; }
  case ",$map" in *=,*|*=) echo "a caller with no target: $map"; return 1 ;; esac
  echo "targets: $map"
  auto=$("$@" | grep -A1 '^  stack,') || { echo "mcu-size failed on the image"; return 1; }
  named=$("$@" --no-auto --indirect "$map" | grep -A1 '^  stack,') ||
    { echo "mcu-size --no-auto --indirect failed on the image"; return 1; }
  [ "$auto" = "$named" ] || { echo "found:"; echo "$auto"; echo "named:"; echo "$named"; return 1; }
  echo "$auto"
}

if plant plain && plant renamed -Ddeep_target=renamed_target; then
  check found_and_counted found_and_counted
  check renamed_still_found renamed_still_found
  check other_type_not_counted other_type_not_counted
  check stale_name_fails stale_name_fails
else
  echo "error: could not build the planted images" >&2
  check planted_images false
fi
check image_named_back image_named_back "$@"

echo "[==========] $run test(s) run."
echo "[  PASSED  ] $((run - failed)) test(s)."
if [ $failed -gt 0 ]; then
  echo "[  FAILED  ] $failed test(s), listed below:"
  for n in "${names[@]}"; do echo "[  FAILED  ] $n"; done
  exit 1
fi
