#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Writes the bash completion of a trackwave binary to OUT, from its own --help texts and the
# spectrum names it lists (packaging/make_completion.awk).
#   packaging/make_completion.sh BIN OUT
set -euo pipefail
bin="$1" out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export LC_ALL=C
mkdir -p "$(dirname "$out")"
{
  "$bin" spectrum --list | awk '{ print "spectrum\t" $1 }'
  "$here/collect_help.sh" "$bin"
} | awk -v body="$here/completion_body.bash" -f "$here/make_completion.awk" >"$out.tmp"
bash -n "$out.tmp"
mv "$out.tmp" "$out"
