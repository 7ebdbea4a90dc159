# SPDX-License-Identifier: GPL-3.0-or-later
# The completion function (appended by packaging/make_completion.sh to the generated tables).
# `trackwave COMMAND` completes to the commands, an option to the command's options, an option's
# value to its values (_trackwave_values), file or directory names, or nothing; `--opt=value`
# too.
_trackwave() {
  local cur="${COMP_WORDS[COMP_CWORD]}" prev="" cmd="${COMP_WORDS[1]:-}"
  ((COMP_CWORD > 0)) && prev="${COMP_WORDS[COMP_CWORD - 1]}"
  COMPREPLY=()
  if ((COMP_CWORD == 1)); then
    mapfile -t COMPREPLY < <(compgen -W "$_trackwave_commands --help --version" -- "$cur")
    return 0
  fi
  # "--format=js" arrives as "--format" "=" "js" (= is a word break).
  if [[ "$cur" == "=" ]]; then
    cur=""
  elif [[ "$prev" == "=" ]] && ((COMP_CWORD > 2)); then
    prev="${COMP_WORDS[COMP_CWORD - 2]}"
  fi
  local kind="${_trackwave_kind["$cmd $prev"]:-}"
  case "$kind" in
    values_file)
      compopt -o filenames 2>/dev/null
      mapfile -t COMPREPLY < <(compgen -W "${_trackwave_values["$cmd $prev"]}" -- "$cur"; compgen -f -- "$cur")
      return 0 ;;
    values) mapfile -t COMPREPLY < <(compgen -W "${_trackwave_values["$cmd $prev"]}" -- "$cur"); return 0 ;;
    file) compopt -o filenames 2>/dev/null; mapfile -t COMPREPLY < <(compgen -f -- "$cur"); return 0 ;;
    dir) compopt -o filenames 2>/dev/null; mapfile -t COMPREPLY < <(compgen -d -- "$cur"); return 0 ;;
    none) return 0 ;;
  esac
  if [[ "$cur" == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${_trackwave_options["$cmd"]:-}" -- "$cur")
  else
    compopt -o filenames 2>/dev/null
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
  fi
  return 0
}
complete -F _trackwave trackwave
