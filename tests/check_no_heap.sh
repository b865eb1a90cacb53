#!/usr/bin/env bash
# The firmware never touches the heap: no object in the firmware library
# references malloc, calloc, realloc or free (nor their aligned variants).
set -eu
lib=${IT2_FW_LIB:-build/host/libit2fw.a}
[ -f "$lib" ] || { echo "error: $lib: not built" >&2; exit 1; }
bad=$(nm -u "$lib" | grep -E '\b(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|_sbrk|sbrk)\b' || true)
if [ -n "$bad" ]; then
  echo "error: $lib references the heap:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "no heap symbols in $lib ($(nm -A "$lib" 2>/dev/null | grep -c ' [TU] ') symbols checked)"
