# SPDX-License-Identifier: GPL-3.0-or-later
# Turns the text `trackwave --help` and `trackwave COMMAND --help` print into tab-separated
# records, so that the manual pages and the shell completion are made from the same text as
# --help (packaging/make_man.sh, packaging/make_completion.sh). Input: one or more help texts,
# each preceded by a line "@help NAME" ("-" for the top level). Output records:
#   help     NAME
#   summary  TEXT                    (the first line after "trackwave[ NAME]: ")
#   usage    TEXT
#   command  NAME  SUMMARY           (top level: the "Commands:" table)
#   exit     TEXT                    (top level: the "Exit status:" paragraph, joined)
#   group    TITLE                   ("Options", "Common options")
#   option   LONG  SHORT  TAKES_ARG(0|1)  DEFAULT  DESCRIPTION (continuation lines joined)
#   example  TEXT
# Boost.ProgramOptions' layout: "  --name arg (=default)   description", "  -h [ --help ]",
# the description wrapped onto lines indented past the option column.

function flush_option() {
  if (opt_long != "") printf "option\t%s\t%s\t%d\t%s\t%s\n", opt_long, opt_short, opt_arg, opt_default, opt_desc
  opt_long = ""
}
function join_text(text, more) { return text == "" ? more : text " " more }
function trim(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }

function flush_exit() { if (mode == "exit") printf "exit\t%s\n", exit_text }

/^@help / {
  flush_option(); flush_exit(); name = $2; mode = "head"; printf "help\t%s\n", name; next
}
mode == "head" && /^trackwave / {
  s = $0; sub(/^trackwave [^:]*: /, "", s); printf "summary\t%s\n", s; mode = "body"; next
}
/^Usage: / { flush_option(); s = $0; sub(/^Usage: /, "", s); printf "usage\t%s\n", s; mode = "body"; next }
/^Commands:$/ { flush_option(); mode = "commands"; next }
/^Exit status: / { flush_option(); s = $0; sub(/^Exit status: /, "", s); exit_text = s; mode = "exit"; next }
/^Example:$/ { flush_option(); mode = "example"; next }
/^[A-Z][A-Za-z ]*:$/ { flush_option(); t = $0; sub(/:$/, "", t); printf "group\t%s\n", t; mode = "options"; next }
/^$/ {
  flush_option()
  if (mode == "exit") { flush_exit(); mode = "body" }
  if (mode == "commands") mode = "body"
  next
}
mode == "exit" { exit_text = join_text(exit_text, trim($0)); next }
mode == "commands" && /^  [a-z]/ {
  cmd = $1; s = $0; sub(/^  [^ ]+ +/, "", s); printf "command\t%s\t%s\n", cmd, s; next
}
mode == "example" && /^  / { printf "example\t%s\n", trim($0); next }
mode == "options" && /^  -/ {
  flush_option()
  line = substr($0, 3); opt_short = ""; opt_arg = 0; opt_default = ""
  if (match(line, /^-[A-Za-z] \[ --[A-Za-z0-9-]+ \]/)) {
    spec = substr(line, 1, RLENGTH); opt_short = substr(spec, 1, 2)
    opt_long = spec; sub(/^-[A-Za-z] \[ /, "", opt_long); sub(/ \]$/, "", opt_long)
  } else {
    match(line, /^--[A-Za-z0-9-]+/); opt_long = substr(line, 1, RLENGTH)
  }
  line = substr(line, RLENGTH + 1)
  if (line ~ /^ arg/) { opt_arg = 1; line = substr(line, 5) }
  if (match(line, /^ \(=[^)]*\)/)) { opt_default = substr(line, 4, RLENGTH - 4); line = substr(line, RLENGTH + 1) }
  opt_desc = trim(line)
  next
}
mode == "options" && /^   / && opt_long != "" { opt_desc = join_text(opt_desc, trim($0)); next }
END { flush_option(); flush_exit() }
