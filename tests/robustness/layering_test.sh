#!/usr/bin/env bash
# The engine's folders are layers, and an include may only point to the same folder or a lower
# layer: no arrow upwards, hence no circle. Reads every #include "folder/..." in engine/ (a folder's
# subfolders, such as scene/kinds/, are part of it), prints the
# folder graph (with --dot FILE, also as Graphviz), and fails naming each upward include.
# Usage: layering_test.sh ENGINE_DIR [--dot FILE]
set -euo pipefail
engine=$1
dot=${3:-}
# Lowest first; folders on one line are one layer and may not include each other.
layers=(
  "shared generated"          # what C++ and GLSL both compile (layout, kinds, hash and noise); generated sources
  "core"                      # errors, text, the image type, the C++ view of the shared hash and noise
  "cache desc"                # content-addressed files; plain descriptions of materials, cameras, lights
  "shader vulkan io"          # GLSL compiling; the device; image files and progress
  "image_module"              # OpenImageIO behind io/image_library.h, a module loaded on first use
  "mesh"                      # triangle meshes, loaders, BVHs
  "scene"                     # scene descriptions, parsing, placement, features
  "gpu"                       # the GPU data layout of a scene
  "render"                    # the renderer
  "accuracy batch preview"    # what is built on renders: trade tables, jobs, the window
  "cli"                       # the command line
)
declare -A layer
for i in "${!layers[@]}"; do for f in ${layers[$i]}; do layer[$f]=$i; done; done
status=0
edges=$(mktemp)
trap 'rm -f "$edges"' EXIT
for dir in "$engine"/*/; do
  from=$(basename "$dir")
  [ -n "${layer[$from]:-}" ] || { echo "layering_test: engine/$from is in no layer (add it to the list)"; status=1; continue; }
  while IFS=: read -r file line text; do
    to=$(sed -E 's/.*#include "([a-z_]+)\/.*/\1/' <<<"$text")
    [ "$to" = "$from" ] && continue
    echo "$from $to" >> "$edges"
    if [ -z "${layer[$to]:-}" ]; then
      echo "layering_test: ${file#"$engine"/}:$line includes $to/, which is in no layer"; status=1
    elif [ "${layer[$to]}" -ge "${layer[$from]}" ]; then
      echo "layering_test: ${file#"$engine"/}:$line: $from/ (layer ${layer[$from]}) includes $to/ (layer ${layer[$to]}): an arrow upwards or sideways"
      status=1
    fi
  done < <(grep -rHn --include='*.h' --include='*.cpp' '^#include "[a-z_]*/' "$dir" 2>/dev/null || true)
done
echo "layering_test: folder graph (from -> to: includes)"
sort "$edges" | uniq -c | awk '{printf "  %s -> %s: %d\n", $2, $3, $1}'
if [ -n "$dot" ]; then
  { echo "digraph engine {"; echo "  rankdir=BT;"
    for i in "${!layers[@]}"; do echo "  { rank=same; ${layers[$i]// /; }; }"; done
    sort -u "$edges" | awk '{printf "  %s -> %s;\n", $1, $2}'; echo "}"; } > "$dot"
  echo "layering_test: wrote $dot"
fi
[ $status -eq 0 ] && echo "layering_test: every include points down a layer"
exit $status
