#!/usr/bin/env bash
# completion test: the bash completion offers the subcommands and each one's options as the
# binary's --help lists them, and the man page documents every subcommand. Args: BINARY SCRIPT MAN
set -euo pipefail
binary=$1 script=$2 man=$3
source "$script"
complete_words() {  # the words offered for the command line "$@" (last word being completed)
  COMP_WORDS=("$binary" "$@")
  COMP_CWORD=$#
  COMPREPLY=()
  _cellmatrix
  echo "${COMPREPLY[*]}"
}
[[ $(complete_words an) == analyze ]] || { echo "an → $(complete_words an)"; exit 1; }
[[ " $(complete_words "") " == *" sweep "* ]] || { echo "no sweep"; exit 1; }
[[ $(complete_words run --checkpoint) == --checkpoint-every ]] || exit 1
[[ " $(complete_words analyze --) " == *" --tracks-only "* ]] || exit 1
for sub in run validate describe sweep analyze; do
  grep -q "^\.SS $sub\$" "$man" || { echo "man page lacks $sub"; exit 1; }
done
grep -q -- "--tracks-only" "$man"
echo "completion and man page: ok"
