#!/usr/bin/env bash
# Does wrapping the board's C codec (firmware/core) slow the host's C++ codec down? Builds
# bench/codec_compare_main.cpp against the C++ codec of REV (default e1fa519, the last
# revision with its own C++ codec) and against this tree, same compiler and flags, and runs
# them alternately 5 times (noisy machine: compare medians of the same run).
#   bash bench/codec_compare.sh [REV]
set -euo pipefail
cd "$(dirname "$0")/.."
rev="${1:-e1fa519}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/old/src"
git archive "$rev" cpp/include | tar -x -C "$tmp/old"
for f in frame_codec cobs crc32 messages; do git show "$rev:cpp/src/io/$f.cpp" > "$tmp/old/src/$f.cpp"; done
flags=(-O3 -DNDEBUG -w)
g++ -std=c++17 "${flags[@]}" -I"$tmp/old/cpp/include" bench/codec_compare_main.cpp "$tmp"/old/src/*.cpp -o "$tmp/old_codec"
for f in sg_cobs sg_crc32 sg_codec; do gcc -std=c11 "${flags[@]}" -Ifirmware/core -c firmware/core/$f.c -o "$tmp/$f.o"; done
g++ -std=c++17 "${flags[@]}" -Icpp/include -Ifirmware/core bench/codec_compare_main.cpp \
  cpp/src/io/{frame_codec,cobs,crc32,messages}.cpp "$tmp"/sg_*.o -o "$tmp/c_codec"
for i in 1 2 3 4 5; do
  "$tmp/old_codec" | sed "s/^/cpp_codec($rev) /"
  "$tmp/c_codec" | sed 's/^/c_codec_wrapped /'
done | sort
