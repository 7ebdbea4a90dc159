# SPDX-License-Identifier: GPL-3.0-or-later
# Writes the bash completion of trackwave from the records of help_records.awk (and "spectrum"
# records: the names `trackwave spectrum --list` prints). What an option's value completes to
# comes from its help, in this order:
#   1. the alternatives its usage line gives ("--format table|json", "--band D1|D2|...|MIN:MAX"),
#      without placeholders (all capitals, or with ':');
#   2. a list its description gives ("...: a, b, c (default ...)", "a, b or c");
#   3. the spectrum model names, for an option whose description points at `spectrum --list`
#      or is "spectrum model";
#   4. the values the same option has in another command where it stands for the same
#      placeholder (batch's --profile NAME takes ingest's --profile NAME|--profile-file F);
#   and file names too when its usage says FILE among them ("--track rigid|flexible|FILE");
#   else file names when its placeholder or description names a file, database or directory
#   (directories only for DIR), else nothing.
BEGIN { FS = "\t"; id = "[a-z0-9][a-z0-9_.-]*" }

function quote(s) { gsub(/'/, "'\\''", s); return "'" s "'" }
function add_word(list, w) { return list == "" ? w : list " " w }

# Values from a usage placeholder "a|b|c".
function usage_values(placeholder,    n, alt, i, out) {
  if (placeholder !~ /\|/) return ""
  n = split(placeholder, alt, "|"); out = ""
  for (i = 1; i <= n; i++)
    if (alt[i] !~ /^-/ && alt[i] !~ /:/ && alt[i] !~ /^[A-Z]+$/ && alt[i] != "") out = add_word(out, alt[i])
  return out
}
# Values from a description that is, or ends in, a plain list of names.
function list_values(text,    cut, n, item, i, out) {
  cut = text
  sub(/ \(.*$/, "", cut); sub(/;.*$/, "", cut)
  if (cut !~ "^" id "((, |, or | or )" id ")+$") return ""
  n = split(cut, item, /, or |, | or /); out = ""
  for (i = 1; i <= n; i++) out = add_word(out, item[i])
  return out
}
function description_values(desc,    v) {
  v = list_values(desc)
  if (v == "" && match(desc, /: /)) v = list_values(substr(desc, RSTART + 2))
  if (v == "" && (desc ~ /spectrum --list/ || desc ~ /--list shows them/ || desc == "spectrum model")) v = spectra
  return v
}
function file_kind(placeholder, desc) {
  if (placeholder == "DIR") return "dir"
  if (placeholder ~ /^(F|FILE|DB)(\.[a-z]+)?$/ || placeholder ~ /(^|\|)FILE(\||$)/ || placeholder ~ /\.toml$/) return "file"
  if (placeholder != "" && placeholder !~ /^(V|V2)$/) return ""
  if (desc ~ /^(vehicle |reader profile TOML |measured irregularity |SQLite |threshold |limits |isolated-defect limits |line-speed )?(file|database|CSV)/) return "file"
  if (desc ~ /(directory|folder)$/) return "dir"
  return ""
}
# The all-capital placeholders of "a|b|NAME|FILE": what the option's value stands for.
function placeholder_names(placeholder,    n, alt, i, out) {
  n = split(placeholder, alt, "|"); out = ""
  for (i = 1; i <= n; i++) if (alt[i] ~ /^[A-Z]+$/) out = add_word(out, alt[i])
  return out
}
function read_usage(text,    n, tok, i) {
  gsub(/[][()]/, " ", text)
  n = split(text, tok, / +/)
  for (i = 1; i < n; i++)
    if (tok[i] ~ /^--/ && tok[i + 1] !~ /^--/ && !((cmd, tok[i]) in placeholder)) placeholder[cmd, tok[i]] = tok[i + 1]
}

$1 == "spectrum" { spectra = add_word(spectra, $2); next }
$1 == "help" { cmd = ($2 == "-" ? "" : $2); next }
$1 == "command" { commands = add_word(commands, $2); next }
cmd == "" { next }
$1 == "usage" { read_usage($2); next }
$1 == "option" {
  opts[cmd] = add_word(opts[cmd], $2)
  if ($3 != "") opts[cmd] = add_word(opts[cmd], $3)
  if ($4 != 1) next
  n_valued++; valued_cmd[n_valued] = cmd; valued_opt[n_valued] = $2
  p = placeholder[cmd, $2]
  v = usage_values(p)
  if (v == "") v = description_values($6)
  values[cmd, $2] = v
  kind[cmd, $2] = file_kind(p, $6)
  holder[cmd, $2] = placeholder_names(p)
  if (v != "") { n = split(holder[cmd, $2], names, " "); for (i = 1; i <= n; i++) if (!(($2, names[i]) in any_values)) any_values[$2, names[i]] = v }
  next
}

END {
  print "# SPDX-License-Identifier: GPL-3.0-or-later"
  print "# bash completion for trackwave. Generated from `trackwave --help` and each command's --help"
  print "# by packaging/make_completion.sh. Do not edit."
  print "_trackwave_commands=" quote(commands)
  print "declare -gA _trackwave_options=() _trackwave_values=() _trackwave_kind=()"
  n = split(commands, names, " ")
  for (i = 1; i <= n; i++) print "_trackwave_options[" names[i] "]=" quote(opts[names[i]])
  for (i = 1; i <= n_valued; i++) {
    c = valued_cmd[i]; o = valued_opt[i]; v = values[c, o]
    if (v == "" && holder[c, o] != "" && ((o, holder[c, o]) in any_values)) v = any_values[o, holder[c, o]]
    k = (v != "" ? (kind[c, o] == "file" ? "values_file" : "values") : kind[c, o] != "" ? kind[c, o] : "none")
    print "_trackwave_kind[" quote(c " " o) "]=" k
    if (v != "") print "_trackwave_values[" quote(c " " o) "]=" quote(v)
  }
  while ((getline line < body) > 0) if (line !~ /^# SPDX-License-Identifier/) print line
}
