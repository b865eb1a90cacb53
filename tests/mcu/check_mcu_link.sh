#!/usr/bin/env bash
# Every MCU image links without the heap and without double precision:
# no malloc/free/_sbrk (nor newlib's reentrant _malloc_r ...), no
# soft-float double routines (__aeabi_d*, __*df*), no printf family. Read
# from both the linker map (what was pulled in and why) and the ELF's
# symbols. A planted object that uses malloc and a double must be caught
# first, so the check is known to bite.
#   check_mcu_link.sh ELF...   (each with its .map beside it)
set -u
heap='malloc|calloc|realloc|free|_sbrk|sbrk|_malloc_r|_free_r|_realloc_r|_calloc_r|__malloc_lock|_sbrk_r'
dbl='__aeabi_d[a-z0-9]*|__aeabi_[fli]2d|__aeabi_ul2d|__[a-z]*df[0-9a-z]*|__extendsfdf2|__truncdfsf2'
io='printf|_printf_r|_vfprintf_r|_svfprintf_r|_vfiprintf_r|puts|_puts_r|fwrite|_write_r'
pat="\\b(${heap}|${dbl}|${io})\\b"

offending() { # symbols of an ELF/object, and names in its map, that match
  { arm-none-eabi-nm "$1" 2>/dev/null | awk '{print $NF}'
    [ -f "${1%.*}.map" ] && grep -oE "$pat" "${1%.*}.map"
  } | grep -xE "$pat" | sort -u
}

plant=$(mktemp -d)
trap 'rm -rf "$plant"' EXIT
printf '#include <stdlib.h>\nvoid *f(float x) { return malloc((size_t)((double)x * 2.0)); }\n' > "$plant/p.c"
arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=soft -O2 -c "$plant/p.c" -o "$plant/p.o"
got=$(offending "$plant/p.o" | tr '\n' ' ')
case "$got" in
  *malloc*__aeabi_*|*__aeabi_*malloc*) ;;
  *) echo "error: the check misses a planted malloc and double (found: $got)" >&2; exit 1 ;;
esac

status=0
for elf in "$@"; do
  [ -f "$elf" ] && [ -f "${elf%.*}.map" ] || { echo "error: $elf or its .map: not built" >&2; status=1; continue; }
  bad=$(offending "$elf")
  if [ -n "$bad" ]; then
    echo "error: $elf links what the MCU must not use:" $bad >&2
    status=1
  else
    echo "ok: $elf: no heap, no double-precision routines, no printf ($(arm-none-eabi-nm "$elf" | wc -l) symbols and the map checked)"
  fi
done
exit $status
