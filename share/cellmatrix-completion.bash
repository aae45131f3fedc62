# bash completion for cellmatrix (installed to share/bash-completion/completions/cellmatrix).
# The subcommands and options are read from the binary's own --help at completion time, so
# this script never lists an option the CLI does not have. Scenario arguments complete to
# .toml files, run folders to directories.
_cellmatrix_help_words() {
  # Options (-x, --long) and, at the top level, subcommand names from `cellmatrix [SUB] --help`.
  "$1" ${2:+"$2"} --help 2>/dev/null | awk '
    /^Subcommands:/ { sub_section = 1; next }
    /^[A-Za-z]/ { sub_section = 0 }
    sub_section && /^  [a-z]/ { print $1; next }
    /^  -/ { n = split($1, parts, ","); for (i = 1; i <= n; ++i) print parts[i] }'
}

_cellmatrix() {
  local cur prev binary sub
  cur=${COMP_WORDS[COMP_CWORD]}
  prev=${COMP_WORDS[COMP_CWORD - 1]}
  binary=${COMP_WORDS[0]}
  sub=""
  local i
  for ((i = 1; i < COMP_CWORD; ++i)); do
    case ${COMP_WORDS[i]} in
      run | validate | describe | sweep | analyze) sub=${COMP_WORDS[i]}; break ;;
    esac
  done
  case $prev in
    --out | --resume) COMPREPLY=($(compgen -d -- "$cur")); return ;;
    --set | --vary | --seed | --mcs | --replicates | --jobs | --measures) return ;;
  esac
  if [[ $cur == -* || -z $sub ]]; then
    COMPREPLY=($(compgen -W "$(_cellmatrix_help_words "$binary" "$sub")" -- "$cur"))
    return
  fi
  case $sub in
    run | validate | sweep) COMPREPLY=($(compgen -f -X '!*.toml' -- "$cur") $(compgen -d -- "$cur")) ;;
    analyze) COMPREPLY=($(compgen -d -- "$cur")) ;;
  esac
}
complete -F _cellmatrix cellmatrix
