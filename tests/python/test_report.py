"""The certification report (docs/python.md "The certification report"): every shipped
scenario's report is one self-contained page that headless Chromium renders without a
console message and not blank, with every section, and with the numbers of the CLI's JSON."""
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import matplotlib.image
import numpy as np
import pytest

import adrcert
from adrcert import _report
from conftest import PAPER, cli, shipped

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and not os.environ.get("ADRCERT_REQUIRE_TOOLS"),
    reason="Debian's chromium is not installed (scripts/bootstrap.sh installs it)")


class _Page(html.parser.HTMLParser):
    """The section ids, the tags and every attribute that could load something."""

    def __init__(self):
        super().__init__()
        self.ids, self.tags, self.loads = [], set(), []

    def handle_starttag(self, tag, attrs):
        self.tags.add(tag)
        for k, v in attrs:
            if tag == "section" and k == "id":
                self.ids.append(v)
            if k in ("src", "href", "xlink:href", "srcset", "data", "action") and v and \
                    not v.startswith("#"):
                self.loads.append((tag, k, v))


def render(path, png, size=(1100, 2400)):
    """Headless Chromium's screenshot of `path`; returns the console lines it logged. A
    browser that exits without a screenshot (or hangs) on a loaded machine is asked once
    more; the page is the same file, so what is asserted about it does not change."""
    stderr = ""
    for _ in range(2):
        with tempfile.TemporaryDirectory() as profile:
            try:
                p = subprocess.run(
                    [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu",
                     "--hide-scrollbars", "--enable-logging=stderr", "--v=0",
                     "--user-data-dir=" + profile, "--window-size=%d,%d" % size,
                     "--screenshot=" + png, "file://" + path],
                    capture_output=True, text=True, timeout=120, check=False)
            except subprocess.TimeoutExpired as e:
                stderr = str(e)
                continue
        stderr = p.stderr
        if os.path.exists(png):
            return [line for line in p.stderr.splitlines() if ":CONSOLE" in line]
    raise AssertionError("no screenshot of %s: %s" % (path, stderr[-2000:]))


def not_blank(png):
    """(share of pixels not near white, number of distinct colours at 4 bits per channel),
    on every second pixel."""
    img = matplotlib.image.imread(png)[::2, ::2, :3]
    inked = (img < 0.9).any(axis=2).mean()
    q = (img * 15).round().astype(np.int32)
    return inked, len(np.unique(q[..., 0] * 256 + q[..., 1] * 16 + q[..., 2]))


@needs_chromium
def test_console_messages_are_seen(tmp_path):
    # The detector itself: a page that logs an error is caught.
    page = tmp_path / "bad.html"
    page.write_text('<p>x</p><script>console.error("adrcert-bad-page")</script>')
    lines = render(str(page), str(tmp_path / "bad.png"), (400, 300))
    assert any("adrcert-bad-page" in line for line in lines)


SCENARIOS = shipped()


def test_there_are_shipped_scenarios():
    assert len(SCENARIOS) >= 20


@needs_chromium
def test_every_shipped_scenario_renders(tmp_path):
    def one(i_path_page):
        i, path, page = i_path_page
        out = str(tmp_path / ("r%02d.html" % i))
        png = str(tmp_path / ("r%02d.png" % i))
        return path, page, render(out, png), not_blank(png)

    # Reports from two threads (their drawing is serialized), the renderings two at a time.
    with ThreadPoolExecutor(max_workers=2) as pool:
        pages = list(pool.map(lambda ip: adrcert.report(ip[1], str(tmp_path / ("r%02d.html" % ip[0]))),
                              enumerate(SCENARIOS)))
        done = list(pool.map(one, [(i, p, page) for (i, p), page in
                                   zip(enumerate(SCENARIOS), pages)]))
    assert len(done) == len(SCENARIOS)
    for path, page, console, (inked, colours) in done:
        parser = _Page()
        parser.feed(page)
        assert parser.ids == [sid for sid, _ in _report.SECTIONS], path
        assert not {"script", "link", "iframe", "object", "embed", "img"} & parser.tags, path
        assert parser.loads == [], (path, parser.loads[:3])
        assert not re.search(r"url\((?!#)|@import", page), path  # url(#id) is in-page
        assert "NaN" not in page and "nan<" not in page, path
        assert console == [], (path, console)
        assert inked > 0.02 and colours > 8, (path, inked, colours)
        assert "<svg" in page


def test_numbers_are_those_of_the_cli():
    path = os.path.join(os.path.dirname(SCENARIOS[0]), "telescope", "50vs_hu_none.json")
    page = adrcert.report(path)
    rc, c, _ = cli("certify", path)
    assert rc == 0
    rc, b, _ = cli("bandwidth", path)
    assert rc == 0
    # The sets and margins as the report prints them (%.10g).
    for value in (b["exact"]["omega_max"], b["optimized_certificate"]["omega_max"],
                  c["optimized_certificate"]["margin"], c["exact"]["T_max"][0],
                  c["sampled"]["max_sample_period"], b["sampled"]["omega_max"]):
        assert "%.10g" % value in page, value
    with open(path, "rb") as f:
        import hashlib
        assert hashlib.sha256(f.read()).hexdigest() in page
    assert adrcert.__version__ in page
    # The scenario's ω is marked on the ω figure.
    assert "scenario ω = 400" in page


def test_escaping_and_bad_input(tmp_path):
    # A file name with markup and control bytes, and a scenario body with them: shown
    # escaped, never as markup or raw bytes.
    name = tmp_path / "<script>alert(1)\x1b[2J.json"
    name.write_text(json.dumps(PAPER).replace('"sine"', '"sine" ') + "\n")
    page = adrcert.report(str(name))
    assert "<script" not in page and "\x1b" not in page
    assert "&lt;script&gt;alert(1)" in page and "\\x1b[2J" in page
    with pytest.raises(ValueError, match="plant.T"):
        adrcert.report(dict(PAPER, plant={"B": 1.0, "T": -1.0}))
    p = subprocess.run([sys.executable, "-m", "adrcert", "report", str(tmp_path / "none.json"),
                        "-o", str(tmp_path / "x.html")], capture_output=True, text=True,
                       check=False)
    assert p.returncode == 2 and "none.json" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "x.html").exists()
    p = subprocess.run([sys.executable, "-m", "adrcert", "report", "-o",
                        str(tmp_path / "missing" / "x.html")], capture_output=True, text=True,
                       check=False)
    assert p.returncode == 2 and "cannot write" in p.stderr, p.stderr
    p = subprocess.run([sys.executable, "-m", "adrcert", "report", "--max-seconds", "-1"],
                       capture_output=True, text=True, check=False)
    assert p.returncode == 2 and "--max-seconds" in p.stderr
    p = subprocess.run([sys.executable, "-m", "adrcert", "--help"], capture_output=True,
                       text=True, check=False)
    assert p.returncode == 0 and "report" in p.stdout
    # The scenario file is never overwritten; a write is whole or nothing.
    before = name.read_bytes()
    with pytest.raises(ValueError, match="the scenario file itself"):
        adrcert.report(str(name), str(name))
    assert name.read_bytes() == before
    assert [f for f in os.listdir(tmp_path) if ".partial." in f] == []


def test_time_limit_is_labelled():
    # A budget too small for the robust stages: the report says which were not computed.
    path = [s for s in SCENARIOS if s.endswith("50vs_hu_none.json")][0]
    page = adrcert.report(path, max_seconds=1e-3)
    assert "time_limit" in page and "not computed" in page


def test_deterministic():
    assert adrcert.report(PAPER) == adrcert.report(PAPER)


def test_region_svg_draws_the_csv_grid(tmp_path):
    """`region --svg`: one cell per grid point, classed as the same run's CSV row says, in a
    standalone SVG that Chromium renders without a message."""
    import csv as csvmod
    import xml.etree.ElementTree as ET

    svg, table = tmp_path / "map.svg", tmp_path / "map.csv"
    scenario = [s for s in SCENARIOS if s.endswith("paper_plant.json")][0]
    rc = subprocess.run([os.environ.get("ADRCERT_CLI", "adrcert"), "region", scenario,
                         "--omega", "0.1:1000:24", "--kappa", "0.001:10:12", "--quiet",
                         "--svg", str(svg), "--csv", str(table)],
                        capture_output=True, text=True, check=False)
    assert rc.returncode == 0, rc.stderr
    ns = {"s": "http://www.w3.org/2000/svg"}
    cells = ET.parse(svg).getroot().findall("s:g[@id='cells']/s:rect", ns)
    rows = list(csvmod.DictReader(open(table, encoding="utf-8")))
    assert len(cells) == len(rows) == 24 * 12

    def want(r):
        if r["paper_certified"] == "1":
            return "paper"
        if r["optimized_certified"] == "1":
            return "certified"
        return "stable" if r["exact_stable"] == "1" else "unstable"

    # Both are κ-major; each cell's <title> names its point (%.6g).
    for cell, r in zip(cells, rows):
        title = cell.find("s:title", ns).text
        omega, kappa = (float(v.split()[1]) for v in title.split(", ")[:2])
        assert omega == pytest.approx(float(r["omega"]), rel=1e-5)
        assert kappa == pytest.approx(float(r["kappa"]), rel=1e-5)
        assert cell.get("class") == want(r), (title, r)
    classes = {c.get("class") for c in cells}
    assert {"certified", "stable", "unstable"} <= classes, classes
    if CHROMIUM is not None:
        png = str(tmp_path / "map.png")
        assert render(str(svg), png, (900, 520)) == []
        inked, colours = not_blank(png)
        assert inked > 0.2 and colours > 4
