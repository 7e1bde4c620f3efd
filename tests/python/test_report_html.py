"""report.html in a real browser: Debian's Chromium, headless, driven by
chromedriver over the WebDriver protocol (plain HTTP, no client package).
The page renders without console errors, sorting a column reorders the
cells, filtering hides the others, and a screenshot is kept in
target/test-artifacts/report-html.png."""

from __future__ import annotations

import base64
import csv
import io
import json
import shutil
import socket
import subprocess
import time
import urllib.error
import urllib.request
from pathlib import Path

from conftest import ROOT, SCENARIOS, cli

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
ARTIFACTS = ROOT / "target" / "test-artifacts"


def sweep_rows(folder: Path) -> tuple[Path, int]:
    """A results CSV of 2 regimes × 3 speeds × 2 waves (12 cells, 3 rows each,
    one a collision) built from one real row; returns it and the cells with regime=none."""
    one = folder / "one.csv"
    done = cli("run", str(SCENARIOS / "gap-9.6.toml"), "--seed", "1", "--out", str(one))
    assert done.returncode == 0, done.stderr
    base = next(csv.DictReader(one.open()))
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(base))
    writer.writeheader()
    seed = 100
    for regime in ["paper", "none"]:
        for speed in [1, 3, 8]:
            for wave in ["off", "on"]:
                for k in range(3):
                    row = dict(base)
                    row.update(
                        scenario="env1",
                        case=f"regime={regime} speed={speed} wave={wave}",
                        seed_set="0",
                        seed=str(seed),
                        traffic_speed_mps=str(speed),
                    )
                    seed += 1
                    if regime == "none" and k > 0:
                        row.update(outcome="timeout", merge_time_s="")
                    else:
                        row["merge_time_s"] = f"{5 + speed + k:.1f}"
                    writer.writerow(row)
    rows = out.getvalue().splitlines()
    rows[5] = rows[5].replace(",merged,", ",collision,", 1)
    path = folder / "sweep.csv"
    path.write_text("\n".join(rows) + "\n")
    return path, 6


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebDriver:
    """Just enough of the W3C WebDriver protocol."""

    def __init__(self, port: int) -> None:
        self.base = f"http://127.0.0.1:{port}"
        self.session = ""

    def call(self, method: str, path: str, body: dict | None = None) -> object:
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method)
        req.add_header("Content-Type", "application/json")
        with urllib.request.urlopen(req, timeout=60) as reply:
            return json.loads(reply.read())["value"]

    def start(self, profile: Path) -> None:
        args = [
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--window-size=1400,1000",
            f"--user-data-dir={profile}",
        ]
        caps = {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": str(CHROMIUM), "args": args},
            "goog:loggingPrefs": {"browser": "ALL"},
        }
        value = self.call("POST", "/session", {"capabilities": {"alwaysMatch": caps}})
        self.session = value["sessionId"]

    def run(self, script: str) -> object:
        return self.call("POST", f"/session/{self.session}/execute/sync", {"script": script, "args": []})

    def element(self, css: str) -> str:
        value = self.call(
            "POST", f"/session/{self.session}/element", {"using": "css selector", "value": css}
        )
        return next(iter(value.values()))

    def console_errors(self) -> list[str]:
        for path in ("/se/log", "/log"):
            try:
                entries = self.call("POST", f"/session/{self.session}{path}", {"type": "browser"})
            except urllib.error.HTTPError:
                continue
            return [e["message"] for e in entries if e.get("level") == "SEVERE"]
        raise AssertionError("chromedriver gave no browser log")


def visible_cells(driver: WebDriver) -> list[str]:
    return driver.run(
        "return Array.from(document.querySelectorAll('#cells tbody tr'))"
        ".filter(r => !r.hidden).map(r => r.cells[0].textContent + '|' + r.cells[4].textContent)"
    )


def test_the_report_page_renders_sorts_and_filters_in_chromium(tmp_path: Path) -> None:
    assert CHROMIUM.is_file() and CHROMEDRIVER.is_file(), (
        "the browser test needs Debian's chromium and chromium-driver "
        "(scripts/test.sh installs them when run as root)"
    )
    results, none_cells = sweep_rows(tmp_path)
    rep = tmp_path / "rep"
    done = cli("report", str(results), "--out-dir", str(rep))
    assert done.returncode == 0, done.stderr
    page = rep / "report.html"
    assert "collision" in page.read_text()
    port = free_port()
    chromedriver = subprocess.Popen(
        [str(CHROMEDRIVER), f"--port={port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        driver = WebDriver(port)
        for _ in range(100):
            try:
                if driver.call("GET", "/status").get("ready"):
                    break
            except OSError:
                time.sleep(0.1)
        driver.start(tmp_path / "profile")
        started = time.monotonic()
        driver.call("POST", f"/session/{driver.session}/url", {"url": page.as_uri()})
        print(f"report.html loaded in {time.monotonic() - started:.2f} s")
        assert driver.run("return document.title").startswith("densemerge report")
        assert driver.run("return window.reportErrors") == []
        assert driver.console_errors() == []
        assert driver.run("return document.images.length") >= 4
        assert driver.run(
            "return Array.from(document.images).every(i => i.complete && i.naturalWidth > 0)"
        ), "every picture decodes"
        before = visible_cells(driver)
        assert len(before) == 12
        # Sort by "Merged": ascending puts the cells with 1 of 3 merged first.
        merged_header = driver.element("#cells thead th:nth-child(5)")
        driver.call("POST", f"/session/{driver.session}/element/{merged_header}/click", {})
        ascending = visible_cells(driver)
        assert ascending != before and sorted(ascending) == sorted(before)
        shares = [float(c.split("|")[1].rstrip(" %")) for c in ascending]
        assert shares == sorted(shares) and shares[0] < shares[-1], shares
        driver.call("POST", f"/session/{driver.session}/element/{merged_header}/click", {})
        descending = [float(c.split("|")[1].rstrip(" %")) for c in visible_cells(driver)]
        assert descending == sorted(descending, reverse=True)
        # Filter: only the cells whose text has every word typed.
        box = driver.element("#cell-filter")
        driver.call("POST", f"/session/{driver.session}/element/{box}/value", {"text": "regime=none"})
        shown = visible_cells(driver)
        assert len(shown) == none_cells and all("regime=none" in c for c in shown), shown
        assert driver.run("return document.getElementById('cell-count').textContent") == (
            f"{none_cells} of 12 cells"
        )
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        shot = driver.call("GET", f"/session/{driver.session}/screenshot")
        (ARTIFACTS / "report-html.png").write_bytes(base64.b64decode(shot))
        assert driver.console_errors() == []
        driver.call("DELETE", f"/session/{driver.session}")
    finally:
        chromedriver.terminate()
        chromedriver.wait(timeout=10)
        shutil.rmtree(tmp_path / "profile", ignore_errors=True)
