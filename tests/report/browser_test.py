#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The HTML report in a real browser (Debian's chromium, headless): the sample report loads
without console errors, shows one row per finding, prints to PDF and renders to PNG; a line
name of <script>alert(1)</script> comes out as text.

usage: browser_test.py TRACKWAVE SOURCE_DIR"""
import json, os, re, shutil, subprocess, sys, tempfile

tw, src = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix=f"trackwave_browser_{os.getpid()}_")
chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if not chromium:
    sys.exit("chromium is not installed: tools/setup.sh installs Debian's chromium")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(*args, **kw):
    r = subprocess.run([tw, *args], cwd=src, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"trackwave {' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return r.stdout


def browser(html, *extra):
    # A fresh profile each time; nothing may reach the network.
    profile = tempfile.mkdtemp(dir=work)
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0", "--hide-scrollbars", *extra,
           "file://" + html]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def console_errors(stderr):
    return [l for l in stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]


db = os.path.join(work, "t.db")
run("ingest", "sample_data/line_a_up.csv", "--db", db)
run("ingest", "sample_data/line_a_down_cn_gbk.csv", "--profile", "cn-inspection-gbk", "--db", db, "--align")
run("ingest", "sample_data/line_a_up_20261218.csv", "--date", "2026-12-18", "--db", db, "--align")
run("analyze", "--db", db, "--all", "--thresholds", "sample_data/thresholds_paper_table3.csv",
    "--limits", "sample_data/limits_example.csv", "--line-speeds", "sample_data/line_speeds.csv",
    "--vehicle", "sample_data/vehicles/crh380.toml")
report = os.path.join(work, "report.html")
run("report", "--db", db, "--line", "HSR-A", "--track", "up", "--out", report)
findings = json.loads(run("findings", "--db", db, "--run", "3", "--format", "json"))["findings"]

r = browser(report, "--dump-dom")
check(r.returncode == 0, "chromium --dump-dom exits 0")
check(not console_errors(r.stderr), f"no console errors ({console_errors(r.stderr)[:3]})")
rows = re.findall(r'<tr data-finding-id="(\d+)"', r.stdout)
check(len(rows) == len(findings) and len(rows) > 0, f"{len(rows)} finding rows for {len(findings)} findings")
check(sorted(map(int, rows)) == sorted(f["id"] for f in findings), "the rows carry the findings' ids")
check(r.stdout.count("<svg") >= 5, "the plots are inline SVG")
# Response scoring: its findings in the table with their unit, the predicted carbody
# acceleration beside each finding shown in detail and along the run.
response_ids = {f["id"] for f in findings if f["kind"] == "response"}
check(len(response_ids) > 0, f"{len(response_ids)} response findings on the sample run")
row_html = dict(re.findall(r'<tr data-finding-id="(\d+)">(.*?)</tr>', r.stdout, re.S))
check(all("m/s²" in row_html.get(str(i), "") for i in response_ids), "response rows give m/s²")
check(all("m/s²" not in v and " mm<" in v for k, v in row_html.items() if int(k) not in response_ids),
      "geometry rows give mm")
details = len(re.findall(r'<div class="detail" id="finding-', r.stdout))
acc = r.stdout.count('aria-label="predicted carbody acceleration around the finding"')
check(details == min(10, len(findings)) and acc == details, f"{acc} acceleration plots for {details} details")
check('aria-label="predicted carbody acceleration along the run"' in r.stdout, "the acceleration along the run")
check("vertical allowable" in r.stdout and "lateral allowable" in r.stdout, "the allowable lines are labelled")
# A response finding in detail shows the history of the predicted acceleration, not the long-wave peak.
shown = re.findall(r'<div class="detail" id="finding-(\d+)">(.*?)(?=<div class="detail"|<h2)', r.stdout, re.S)
resp = [body for fid, body in shown if int(fid) in response_ids]
# Run 2 was recorded against the kilometre direction with a shorter response band: its
# accelerations are not comparable, so the history has the other two runs and the report says why.
check(len(resp) > 0 and all("carbody_acc_z_ms2: 2 runs" in b and "carbody acc_z, max [m/s^2]" in b for b in resp),
      f"{len(resp)} response details with the acceleration's history")
check("trend of carbody_acc_z_ms2: run 2 was scored with" in r.stdout and "so it is left out" in r.stdout,
      "the report says why run 2 is not in the acceleration's history")
check(all("long_wave_peak_mm: 3 runs" in b for fid, b in shown if int(fid) not in response_ids),
      "geometry details with the long-wave history")
check(not re.search(r'(src|href)="(https?:)?//', r.stdout), "nothing refers to the network")

png, pdf = os.path.join(work, "report.png"), os.path.join(work, "report.pdf")
r = browser(report, "--window-size=1200,3000", f"--screenshot={png}")
check(r.returncode == 0 and os.path.exists(png), "renders to PNG")
with open(png, "rb") as f:
    check(f.read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(png) > 50_000, "the PNG has content")
r = browser(report, "--no-pdf-header-footer", f"--print-to-pdf={pdf}")
check(r.returncode == 0 and os.path.exists(pdf), "prints to PDF")
with open(pdf, "rb") as f:
    data = f.read()
pages = len(re.findall(rb"/Type\s*/Page[^s]", data))
check(data.startswith(b"%PDF") and pages >= 2, f"the PDF has {pages} pages")
# A4 landscape: 842 x 595 points.
box = re.search(rb"/MediaBox\s*\[\s*0\s+0\s+([\d.]+)\s+([\d.]+)", data)
check(box is not None and abs(float(box[1]) - 841.9) < 2 and abs(float(box[2]) - 595.3) < 2,
      f"the PDF pages are A4 landscape ({box[1].decode() if box else '?'} x {box[2].decode() if box else '?'} pt)")

# A hostile line name comes out as text.
db2 = os.path.join(work, "x.db")
evil = "<script>alert(1)</script>"
run("ingest", "sample_data/line_a_up.csv", "--db", db2, "--line", evil, "--vehicle", 'car "7" & <b>bold</b>')
run("analyze", "--db", db2, "--all", "--thresholds", "sample_data/thresholds_paper_table3.csv",
    "--line-speed-kmh", "350")
report2 = os.path.join(work, "evil.html")
run("report", "--db", db2, "--run", "1", "--out", report2)
r = browser(report2, "--dump-dom")
check(not console_errors(r.stderr), "no console errors with the hostile name")
check(r.stdout.count("<script>") == 1, "the only script element is the report's own")
check("&lt;script&gt;alert(1)&lt;/script&gt;" in r.stdout, "the line name is shown as text")
check("<b>bold</b>" not in r.stdout, "markup in the vehicle name is text")
check("predicted carbody acceleration" not in r.stdout.replace("scores the predicted carbody acceleration", ""),
      "no acceleration plots without response scoring")

shutil.rmtree(work, ignore_errors=True)
sys.exit(1 if failures else 0)
