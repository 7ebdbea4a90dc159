#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Prints the records of packaging/help_records.awk for a trackwave binary: its top-level help
# and every command's --help, the commands taken from the top-level list.
#   packaging/collect_help.sh BIN
set -euo pipefail
bin="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export LC_ALL=C
{
  echo "@help -"
  "$bin" --help
  for cmd in $("$bin" --help | awk '/^Commands:$/ { f = 1; next } f && /^  [a-z]/ { print $1 } f && /^$/ { exit }'); do
    echo "@help $cmd"
    "$bin" "$cmd" --help
  done
} | awk -f "$here/help_records.awk"
