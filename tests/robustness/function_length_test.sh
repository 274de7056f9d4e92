#!/usr/bin/env bash
# Functions a screen long: fails naming every function in the given folders (C++ and GLSL) whose
# definition, from its first line to its closing brace, is longer than LIMIT lines. A definition
# starts at a line indented by at most two spaces (top level, or a member defined in its class)
# that opens a parameter list and is no statement; its body is counted by brace depth, with
# strings, character literals and // comments left out.
# Usage: function_length_test.sh LIMIT DIR...
set -euo pipefail
limit=$1
shift
status=0
while IFS= read -r -d '' file; do
  awk -v limit="$limit" -v file="$file" '
    function code(s) {  # the line without literals and // comments
      gsub(/"([^"\\]|\\.)*"/, "\"\"", s); gsub(/'"'"'([^'"'"'\\]|\\.)*'"'"'/, "0", s); sub(/\/\/.*/, "", s); return s
    }
    { line[NR] = $0 }
    END {
      for (i = 1; i <= NR; ++i) {
        s = code(line[i])
        if (s !~ /^(  )?[A-Za-z_~][A-Za-z0-9_:<>,*&~ ]*[A-Za-z0-9_>~] *\(/) continue
        if (s ~ /^ *(if|for|while|switch|return|else|case|do|using|typedef)[ (]/ || s ~ /; *$/) continue
        split(s, before, "("); if (before[1] ~ /=/) continue
        open = 0
        for (k = i; k <= NR && k < i + 8; ++k) {
          t = code(line[k])
          if (index(t, "{")) { open = k; break }
          if (index(t, ";")) break
        }
        if (!open) continue
        depth = 0
        for (e = open; e <= NR; ++e) {
          t = code(line[e]); depth += gsub(/{/, "{", t) - gsub(/}/, "}", t)
          if (depth <= 0) break
        }
        n = e - i + 1
        if (n > limit) { printf "function_length_test: %s:%d: %d lines: %s\n", file, i, n, substr(line[i], 1, 90); bad = 1 }
        i = e
      }
      exit bad
    }' "$file" || status=1
done < <(find "$@" -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.glsl' -o -name '*.comp' \) -print0 | sort -z)
[ $status -eq 0 ] && echo "function_length_test: every function is at most $limit lines"
exit $status
