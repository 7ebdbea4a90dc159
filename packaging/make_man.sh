#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Writes trackwave.1 and trackwave-COMMAND.1 into OUT from the binary's own --help texts
# (packaging/help_records.awk, packaging/make_man.awk).
#   packaging/make_man.sh BIN OUT VERSION DATE DATADIR SYSTEMDDIR DOCDIR
set -euo pipefail
bin="$1" out="$2" version="$3" date="$4" datadir="$5" systemddir="$6" docdir="$7"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$out"
rm -f "$out"/trackwave*.1
files="$out/files.roff.tmp"
sed -e "s|@DATADIR@|$datadir|g" -e "s|@SYSTEMDDIR@|$systemddir|g" -e "s|@DOCDIR@|$docdir|g" \
  "$here/man/files.roff" >"$files"
"$here/collect_help.sh" "$bin" |
  LC_ALL=C awk -v out="$out" -v version="$version" -v date="$date" \
    -v env_roff="$here/man/environment.roff" -v files_roff="$files" -f "$here/make_man.awk"
rm -f "$files"
