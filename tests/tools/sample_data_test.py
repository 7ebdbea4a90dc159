#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""make_sample_data writes the bundled sample data byte for byte (sample_data/README.md: it is
deterministic), and its command line refuses what it cannot use with exit 2 and a message.

    sample_data_test.py MAKE_SAMPLE_DATA SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

exe, source = sys.argv[1], sys.argv[2]
bundled = os.path.join(source, "sample_data")
failures = []


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as out:
    r = run(out)
    if r.returncode != 0:
        sys.exit(f"make_sample_data {out}: exit {r.returncode}: {r.stderr}")
    written = sorted(os.listdir(out))
    if len(written) < 7:
        failures.append(f"expected the 7 sample files, got {written}")
    for name in written:
        with open(os.path.join(out, name), "rb") as a, open(os.path.join(bundled, name), "rb") as b:
            if a.read() != b.read():
                failures.append(f"{name}: differs from sample_data/{name} (rerun make_sample_data sample_data?)")

    # Usage: --help on stdout, exit 0; the rest refused with exit 2 naming what was wrong.
    r = run("--help")
    if r.returncode != 0 or not r.stdout.startswith("usage: make_sample_data OUTPUT_DIR"):
        failures.append(f"--help: exit {r.returncode}, stdout {r.stdout!r}")
    if os.path.exists("--help"):
        failures.append("--help made a folder or file named --help")
    cases = [
        (["--verbose"], "usage: make_sample_data"),
        ([], "usage: make_sample_data"),
        ([os.path.join(out, "missing")], "expected an existing folder"),
        (["--plain", os.path.join(out, "p.csv"), "ten"], 'LENGTH_M = "ten": expected a length in metres'),
        (["--plain", os.path.join(out, "p.csv"), "0"], 'LENGTH_M = "0": expected a length in metres'),
        (["--plain", os.path.join(out, "p.csv"), "100m"], 'LENGTH_M = "100m"'),
    ]
    for args, message in cases:
        r = run(*args)
        if r.returncode != 2 or message not in r.stderr:
            failures.append(f"{args}: exit {r.returncode}, stderr {r.stderr!r}; expected exit 2 and {message!r}")
    # A file that cannot be written: exit 1 naming it.
    target = os.path.join(out, "no", "such", "p.csv")
    r = run("--plain", target, "100")
    if r.returncode != 1 or f"cannot write {target}" not in r.stderr:
        failures.append(f"--plain {target}: exit {r.returncode}, stderr {r.stderr!r}")
    r = run("--plain", os.path.join(out, "p.csv"), "100")
    if r.returncode != 0 or "wrote 401 rows" not in r.stdout:
        failures.append(f"--plain 100: exit {r.returncode}, stdout {r.stdout!r}")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
