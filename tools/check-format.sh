#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails, listing them, when tracked C++ files differ from what .clang-format (Google, 100 columns)
# makes of them. Fix with: git ls-files '*.h' '*.cc' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check-format: clang-format not found" >&2; exit 1; }
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.h' '*.cc')
if [ ${#bad[@]} -gt 0 ]; then
  printf 'check-format: not formatted by .clang-format:\n'; printf '  %s\n' "${bad[@]}"; exit 1
fi
echo "check-format: $(git ls-files '*.h' '*.cc' | wc -l) files formatted"
