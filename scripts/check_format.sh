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
# One clang-format process for every file (one per file took seconds): it names each violation
# "file:line:col: error: ...", so the files that differ are the distinct names in front.
unformatted=()
if ! report=$(clang-format --dry-run --Werror --ferror-limit=1 "${files[@]}" 2>&1); then
  mapfile -t unformatted < <(grep -oE '^[^:]+:[0-9]+:[0-9]+: error' <<<"${report}" | cut -d: -f1 | sort -u)
  [ "${#unformatted[@]}" -gt 0 ] || { echo "check_format.sh: clang-format failed: ${report}" >&2; exit 2; }
fi
if [ "${#unformatted[@]}" -gt 0 ]; then
  echo "check_format.sh: ${#unformatted[@]} file(s) differ from .clang-format:" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "check_format.sh: ${#files[@]} files formatted as .clang-format says"
