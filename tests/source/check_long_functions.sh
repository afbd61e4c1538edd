#!/usr/bin/env bash
# Every function over MAX_LINES lines in core/ hal/ rt/ app/ must be in the
# allowlist with its reason; an allowlisted function that is no longer that
# long must leave the list, so it stays short and true. Function extents come
# from universal-ctags (--fields=+ne: start line and end line).
# Usage: check_long_functions.sh REPO_ROOT [ALLOWLIST]; exit 77 without ctags.
set -euo pipefail
root="$1"
allow="${2:-$root/tests/source/long_functions.allow}"
readonly MAX_LINES=100

ctags_bin="$(command -v ctags-universal || command -v ctags || true)"
if [ -z "$ctags_bin" ] || ! "$ctags_bin" --version 2>/dev/null | grep -q "Universal Ctags"; then
  echo "SKIP: universal-ctags is not installed (scripts/setup installs it)"
  exit 77
fi

# "path name lines" of every C/C++ function definition over MAX_LINES lines.
long="$(cd "$root" && "$ctags_bin" -R --languages=C,C++ --kinds-C++=f --kinds-C=f \
  --fields=+ne -f - core hal rt app |
  awk -F'\t' -v max="$MAX_LINES" '{
    line = ""; end = ""
    for (i = 4; i <= NF; i++) {
      if ($i ~ /^line:/) line = substr($i, 6)
      if ($i ~ /^end:/) end = substr($i, 5)
    }
    if (line != "" && end != "" && end - line + 1 > max) print $2, $1, end - line + 1
  }' | sort)"

# Allowlist lines: "path function: reason"; # comments and blank lines skipped.
listed="$({ grep -v '^[[:space:]]*\(#\|$\)' "$allow" || true; } | sed 's/:.*//' | sort)"
status=0
while read -r path name lines; do
  [ -n "$path" ] || continue
  if ! grep -qxF "$path $name" <<< "$listed"; then
    echo "FAIL: $path $name is $lines lines (over $MAX_LINES): split it into named stages," \
      "or add '$path $name: <why it stays long>' to ${allow#"$root"/}"
    status=1
  fi
done <<< "$long"
while read -r path name; do
  [ -n "$path" ] || continue
  if ! awk -v p="$path" -v n="$name" '$1 == p && $2 == n { f = 1 } END { exit !f }' <<< "$long"; then
    echo "FAIL: ${allow#"$root"/} lists $path $name, which is not over $MAX_LINES lines" \
      "(or no longer exists): remove its line"
    status=1
  fi
done <<< "$listed"
if [ "$status" -eq 0 ]; then
  echo "OK: $(grep -c . <<< "$long" || true) function(s) over $MAX_LINES lines, each allowlisted"
fi
exit "$status"
