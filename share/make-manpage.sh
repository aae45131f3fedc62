#!/usr/bin/env bash
# Writes the man page cellmatrix.1 from the binary's own help (help2man), with every
# subcommand's --help as a section, so the page says what the CLI does. Args: BINARY OUT.
set -euo pipefail
binary=$1 out=$2
include=$(mktemp)
trap 'rm -f "$include"' EXIT
{
  echo "[SUBCOMMANDS]"
  for sub in run validate describe sweep analyze; do
    echo ".SS $sub"
    echo ".nf"
    "$binary" "$sub" --help | sed -e 's/\\/\\e/g' -e 's/^\./\\\&./'
    echo ".fi"
  done
  echo "[SEE ALSO]"
  echo "The README and docs/ of the source tree; \`cellmatrix describe\` lists every scenario key."
} > "$include"
version=$("$binary" --version | cut -d" " -f1)
help2man --no-info --no-discard-stderr --section 1 --locale C.UTF-8 \
  --version-string "cellmatrix $version" \
  --name "cell-ECM mechanics with the Cellular Potts Model and a finite-element substrate" \
  --include "$include" --output "$out" "$binary"
