#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Writes trackwave.1 and trackwave-COMMAND.1 into OUT from the binary's own --help texts
# (packaging/help_records.awk, packaging/make_man.awk). The folders of the installation in
# trackwave.1's FILES stay @TRACKWAVE_DATADIR@, @TRACKWAVE_SYSTEMDDIR@ and @TRACKWAVE_DOCDIR@:
# the install step fills them in for its prefix (cmake/Packaging.cmake).
#   packaging/make_man.sh BIN OUT VERSION DATE
set -euo pipefail
bin="$1" out="$2" version="$3" date="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$out"
rm -f "$out"/trackwave*.1
"$here/collect_help.sh" "$bin" |
  LC_ALL=C awk -v out="$out" -v version="$version" -v date="$date" \
    -v env_roff="$here/man/environment.roff" -v files_roff="$here/man/files.roff" -f "$here/make_man.awk"
