#!/usr/bin/env bash
# Fails (listing the files) when a tracked C/C++ file differs from what .clang-format makes of it.
# Fix with: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang-format >/dev/null || { echo "check_format.sh: clang-format missing (apt-get install clang-format)" >&2; exit 2; }
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
else  # an exported tree without .git
  mapfile -t files < <(find modules plugins apps test bench fuzz python examples -name '*.cpp' -o -name '*.hpp' -o -name '*.h')
fi
unformatted=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "${f}" 2>/dev/null || unformatted+=("${f}")
done
if [ "${#unformatted[@]}" -gt 0 ]; then
  echo "check_format.sh: ${#unformatted[@]} file(s) differ from .clang-format:" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "check_format.sh: ${#files[@]} files formatted as .clang-format says"
