#!/bin/sh
# Lists every allocator or exception symbol that the given object files or libraries reference
# (undefined symbols, as nm shows them), and fails when there is one. Covers the C allocators
# (malloc, calloc, realloc, free, aligned_alloc, posix_memalign, memalign, valloc, pvalloc),
# every operator new and delete (plain, array, nothrow, aligned: nm -C names them all
# "operator new(...)"), and the exception runtime.
#   check_no_allocators.sh FILE...
set -u
if [ $# -eq 0 ]; then
  echo "check_no_allocators.sh: no files" >&2
  exit 2
fi
for f in "$@"; do
  [ -f "$f" ] || { echo "check_no_allocators.sh: no file $f" >&2; exit 2; }
done
syms=$(nm -C "$@" | grep -E ' U (malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|operator new|operator delete|__cxa_allocate_exception|__cxa_throw)\b' | sort -u)
if [ -n "$syms" ]; then
  echo "allocator or exception symbols referenced:"
  echo "$syms"
  exit 1
fi
echo "no allocator or exception symbols in: $*"
