#!/bin/sh
# Fails when a linked firmware image contains an allocator or the exception runtime: any symbol,
# defined or not, named like newlib's or libstdc++'s heap (malloc, _malloc_r, free, calloc,
# realloc, memalign, _sbrk, operator new/delete) or exceptions (__cxa_allocate_exception,
# __cxa_throw). On a static image the linker has already pulled in whatever was called, so this is
# the no-heap proof for the flash image (DESIGN.md section 5).
#   check_image_no_allocators.sh NM IMAGE
set -u
if [ $# -ne 2 ] || [ ! -f "$2" ]; then
  echo "usage: check_image_no_allocators.sh NM IMAGE (an existing file)" >&2
  exit 2
fi
syms=$("$1" -C "$2" | grep -E ' [A-Za-z] (_?_?(malloc|calloc|realloc|free|memalign|aligned_alloc|posix_memalign|valloc|pvalloc)(_r)?|_?_sbrk(_r)?|operator new|operator delete|__cxa_allocate_exception|__cxa_throw)\b' | sort -u)
if [ -n "$syms" ]; then
  echo "check_image_no_allocators.sh: $2 contains allocator or exception symbols:"
  echo "$syms"
  exit 1
fi
echo "no allocator or exception symbols in $2"
