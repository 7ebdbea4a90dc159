#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Checks the generated manual pages: trackwave.1 and one trackwave-COMMAND.1 for each command
# BIN lists, each with the sections a page needs, each formatted by groff with every warning on
# (-ww) and none given.
#   packaging/check_man.sh MAN1_DIR BIN
set -uo pipefail
dir="$1" bin="$2"
failures=0
fail() { echo "check_man: $*" >&2; failures=$((failures + 1)); }
pages=(trackwave)
for cmd in $("$bin" --help | awk '/^Commands:$/ { f = 1; next } f && /^  [a-z]/ { print $1 } f && /^$/ { exit }'); do
  pages+=("trackwave-$cmd")
done
[ ${#pages[@]} -gt 10 ] || fail "$bin lists only ${#pages[@]} commands"
for page in "${pages[@]}"; do
  f="$dir/$page.1"
  [ -s "$f" ] || { fail "$f: missing"; continue; }
  for section in NAME SYNOPSIS DESCRIPTION '"EXIT STATUS"' ENVIRONMENT '"SEE ALSO"'; do
    grep -q "^\.SH $section\$" "$f" || fail "$f: no $section section"
  done
  warnings="$(groff -ww -z -man -Tutf8 "$f" 2>&1)"
  [ -z "$warnings" ] || fail "$f: groff -ww: $warnings"
done
grep -q '^\.SH OPTIONS$' "$dir/trackwave-analyze.1" || fail "trackwave-analyze.1: no OPTIONS"
grep -q 'TRACKWAVE_FFT_WISDOM' "$dir/trackwave.1" || fail "trackwave.1: TRACKWAVE_FFT_WISDOM not documented"
extra="$(comm -13 <(printf '%s.1\n' "${pages[@]}" | sort) <(cd "$dir" && ls -- *.1 | sort))"
[ -z "$extra" ] || fail "$dir: pages of no command: $extra"
[ "$failures" -eq 0 ] || { echo "check_man: $failures problem(s)" >&2; exit 1; }
echo "check_man: ${#pages[@]} pages, groff -ww clean"
