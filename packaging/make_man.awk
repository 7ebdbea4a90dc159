# SPDX-License-Identifier: GPL-3.0-or-later
# Writes the manual pages from the records of help_records.awk: trackwave.1 (the commands, exit
# status, environment, files) and trackwave-COMMAND.1 for each command (its usage, options and
# example, exactly as its --help gives them). Variables: out (folder), version, date,
# env_roff and files_roff (roff fragments for ENVIRONMENT and FILES of trackwave.1).
BEGIN { FS = "\t" }

# Text for roff: backslashes and hyphens escaped, no line starting with a control character.
function roff(s) {
  gsub(/\\/, "\\e", s); gsub(/-/, "\\-", s)
  if (s ~ /^[.']/) s = "\\&" s
  return s
}
function header(file, title, name, summary) {
  printf ".\\\" Generated from `trackwave%s --help` by packaging/make_man.sh. Do not edit.\n", name == "" ? "" : " " name > file
  printf ".TH %s 1 \"%s\" \"trackwave %s\" \"trackwave manual\"\n", toupper(title), date, version > file
  printf ".nh\n.ad l\n.SH NAME\n%s \\- %s\n", roff(title), roff(summary) > file
}
function include(file, fragment,    line) {
  while ((getline line < fragment) > 0) print line > file
  close(fragment)
}
function finish_command(   file) {
  if (cmd == "") return
  file = out "/trackwave-" cmd ".1"
  if (examples != "") printf ".SH EXAMPLE\n.nf\n.RS\n%s.RE\n.fi\n", examples > file
  printf ".SH \"EXIT STATUS\"\n%s\n", roff(exit_text) > file
  printf ".SH ENVIRONMENT\nThe variables of\n.BR trackwave (1).\n" > file
  printf ".SH \"SEE ALSO\"\n.BR trackwave (1)\n" > file
  close(file)
  cmd = ""; examples = ""
}

$1 == "help" { finish_command(); current = $2; if ($2 != "-") cmd = $2; next }
$1 == "exit" { exit_text = $2; next }
$1 == "command" { n_commands++; command_name[n_commands] = $2; command_summary[$2] = $3; next }
current == "-" && $1 == "summary" { top_summary = $2; next }
current == "-" { next }
$1 == "summary" {
  file = out "/trackwave-" cmd ".1"
  header(file, "trackwave-" cmd, cmd, command_summary[cmd])
  summary_text = $2
  next
}
$1 == "usage" {
  printf ".SH SYNOPSIS\n%s\n.SH DESCRIPTION\n%s\n", roff($2), roff(summary_text) > file
  next
}
$1 == "group" { printf ($2 == "Options" ? ".SH OPTIONS\n" : ".SS \"%s\"\n"), roff($2) > file; next }
$1 == "option" {
  printf ".TP\n\\fB%s\\fR", ($3 != "" ? roff($3) ", " : "") roff($2) > file
  if ($4 == 1) printf " \\fIvalue\\fR" > file
  if ($5 != "") printf " (default: %s)", roff($5) > file
  printf "\n%s\n", roff($6) > file
  next
}
$1 == "example" { examples = examples roff($2) "\n"; next }

END {
  finish_command()
  file = out "/trackwave.1"
  header(file, "trackwave", "", top_summary)
  printf ".SH SYNOPSIS\n\\fBtrackwave\\fR \\fICOMMAND\\fR [\\fIOPTIONS\\fR]\n.br\n" > file
  printf "\\fBtrackwave\\fR \\fICOMMAND\\fR \\fB\\-\\-help\\fR\n.br\n\\fBtrackwave \\-\\-help\\fR | \\fB\\-\\-version\\fR\n" > file
  printf ".SH DESCRIPTION\n\\fBtrackwave\\fR: %s. Each command has a page of its own, listed below.\n", roff(top_summary) > file
  printf ".SH COMMANDS\n" > file
  for (i = 1; i <= n_commands; i++)
    printf ".TP\n.BR trackwave\\-%s (1)\n%s\n", roff(command_name[i]), roff(command_summary[command_name[i]]) > file
  printf ".SH \"EXIT STATUS\"\n%s\n", roff(exit_text) > file
  printf ".SH ENVIRONMENT\n" > file; include(file, env_roff)
  printf ".SH FILES\n" > file; include(file, files_roff)
  printf ".SH \"SEE ALSO\"\n" > file
  for (i = 1; i <= n_commands; i++)
    printf ".BR trackwave\\-%s (1)%s\n", roff(command_name[i]), i < n_commands ? "," : "" > file
  close(file)
}
