#!/usr/bin/env bash
# Fuzzes the scene parser, the job parser and the mesh loader for SECONDS in all (a third each),
# after replaying every kept regression input. Seeds: the shipped scenes, meshes and textures'
# neighbours, tests/fuzz/seeds; dictionary: tests/fuzz/scene.dict. A finding (crash, abort,
# timeout, memory past 2 GiB) is kept in tests/fuzz/regressions/TARGET/ and fails the run.
#   tests/fuzz/run.sh 600        # ten minutes
# Uses the sanitize preset's build (clang, ASan, UBSan, coverage for libFuzzer), building its
# fuzz targets first when needed.
set -euo pipefail
seconds=${1:?usage: tests/fuzz/run.sh SECONDS}
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize --target scene_fuzzer job_fuzzer mesh_fuzzer
bin=build/sanitize/tests/fuzz
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Working corpora, seeded fresh each run (libFuzzer adds what it finds new to them).
mkdir -p "$work/scene" "$work/job" "$work/mesh"
cp scenes/*.json "$work/scene/"
cp tests/fuzz/seeds/job/*.json "$work/job/"
# Mesh seeds: the format byte (mesh_fuzzer.cpp: 0 .ply, 1 .obj, 2 .glb, 3 .gltf) then the file.
i=0
for f in scenes/meshes/*.ply scenes/meshes/*.obj scenes/meshes/*.glb; do
  case "$f" in *.ply) b='\x00' ;; *.obj) b='\x01' ;; *.glb) b='\x02' ;; esac
  { printf "$b"; cat "$f"; } > "$work/mesh/seed$i"
  i=$((i + 1))
done

export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1
status=0
per=$(( seconds / 3 > 1 ? seconds / 3 : 1 ))
for target in scene_fuzzer job_fuzzer mesh_fuzzer; do
  kept=tests/fuzz/regressions/$target
  mkdir -p "$kept"
  if compgen -G "$kept/*" >/dev/null; then
    echo "fuzz: $target: replaying $(ls "$kept" | wc -l) kept input(s)"
    "$bin/$target" "$kept"/* || status=1
  fi
  echo "fuzz: $target for $per s"
  corpus=$work/${target%_fuzzer}
  # A working folder per target: libFuzzer writes crash-*, timeout-* and oom-* there.
  (cd "$kept" && "$root/$bin/$target" -max_total_time="$per" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
     -dict="$root/tests/fuzz/scene.dict" -print_final_stats=1 "$corpus") || status=1
done
if [ $status -ne 0 ]; then
  echo "fuzz: FINDINGS kept in tests/fuzz/regressions/ (replayed by every later run)" >&2
fi
exit $status
