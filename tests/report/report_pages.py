#!/usr/bin/env python3
"""report.html (issue 30), end to end.

  report_pages.py run MDP OUT -- ARGS...   the fixture: a fresh OUT, then `MDP ARGS --out OUT`
  report_pages.py static MDP DIR           the page's structure; `mdp report DIR` rebuilds it byte for byte
                                           (DIR: a compare's folder, or a fit's: its parameters table)
  report_pages.py browser DIR [PAGE...]    headless Chromium loads DIR/report.html from file:// and uses it; then
                                           each PAGE (a fit's folder: its parameters table and cost chart)
  report_pages.py measure PAGE [N]         a benchmark, not a test: the page's size and, over N loads in
                                           one Chromium, the time from navigation to its script's end and
                                           to the load event (docs/report.md)
  report_pages.py screenshot PAGE PNG [ID] the page (scrolled to element ID) as the README shows it

The browser check needs Debian's chromium, chromium-driver and python3-selenium; without them it
exits 77 (skipped) with one line naming them, unless MDP_REQUIRE_BROWSER=1 (CI), when that fails.
Under the sanitizers (MDP_SANITIZED=1) every check is skipped: they run the Release `mdp` only.
"""
import html.parser
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
PACKAGES = "chromium chromium-driver python3-selenium"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


class Tables(html.parser.HTMLParser):
    """The rows (first cells) of the table with id `table` and every src/href value of a page."""

    def __init__(self, table="results-table"):
        super().__init__()
        self.table = table
        self.tables, self.links, self.rows = 0, [], []
        self._in_results = self._in_body = self._first = False
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for k in ("src", "href"):
            if k in a:
                self.links.append(a[k])
        if tag == "table":
            self.tables += 1
            self._in_results = a.get("id") == self.table
        elif self._in_results and tag == "tbody":
            self._in_body = True
        elif self._in_body and tag == "tr":
            self._first = True
        elif self._in_body and tag == "td" and self._first:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag == "table":
            self._in_results = self._in_body = False
        elif tag == "td" and self._cell is not None:
            self.rows.append(self._cell)
            self._cell, self._first = None, False

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def page_of(args, out):
    """Where a run's page is: a fit's folder, a tuning's FILE.html, a compare's or sweep's folder."""
    if args[0] == "fit":
        return os.path.join(os.path.dirname(out), "report.html")
    return out[:-len(".yaml")] + ".html" if out.endswith(".yaml") else os.path.join(out, "report.html")


def run(mdp, out, args):
    shutil.rmtree(os.path.dirname(out) if args[0] == "fit" else out, ignore_errors=True)
    for f in (out, out[:-len(".yaml")] + ".html"):
        if f.endswith((".yaml", ".html")) and os.path.exists(f):
            os.remove(f)
    r = subprocess.run([mdp] + args + ["--out", out], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        fail("{} exited {}:\n{}".format(" ".join(args), r.returncode, r.stdout[-4000:]))
    page = page_of(args, out)
    if not os.path.exists(page):
        fail("no " + page)
    print("wrote " + out)


def static(mdp, d):
    page = os.path.join(d, "report.html")
    with open(page, "rb") as f:
        first = f.read()
    fit = os.path.exists(os.path.join(d, "fit.json"))
    parser = Tables("fit-parameters" if fit else "results-table")
    parser.feed(first.decode("utf-8"))
    if fit:
        names = [p["key"] for p in json.load(open(os.path.join(d, "fit.json")))["parameters"]]
        if parser.rows != names:
            fail("parameters table rows {} != fit.json parameters {}".format(parser.rows, names))
    else:
        names = [c["name"] for c in json.load(open(os.path.join(d, "results.json")))["controllers"]]
        if parser.rows != names:
            fail("results table rows {} != results.json rows {}".format(parser.rows, names))
    bad = [u for u in parser.links if re.match(r"\s*(https?:)?//", u, re.I)]
    if bad:
        fail("src/href to the network: {}".format(bad[:5]))
    with tempfile.TemporaryDirectory() as t:  # the page from a copy of the folder: the same bytes
        copy = os.path.join(t, "run")
        shutil.copytree(d, copy)
        os.remove(os.path.join(copy, "report.html"))
        r = subprocess.run([mdp, "report", copy], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            fail("mdp report exited {}: {}".format(r.returncode, r.stdout))
        with open(os.path.join(copy, "report.html"), "rb") as f:
            if f.read() != first:
                fail("mdp report of a copy of {} wrote other bytes than compare".format(d))
        # A folder that is no run's, and a broken results.json: a message naming it, no page.
        os.remove(os.path.join(copy, "report.html"))
        damaged = ("fit.json", "{\"parameters\": [1") if fit else ("results.json", "{\"controllers\": [1")
        for what, damage in (damaged, ("", None)):
            if damage is None:
                shutil.rmtree(copy)
                os.mkdir(copy)
            else:
                with open(os.path.join(copy, what), "w") as f:
                    f.write(damage)
            r = subprocess.run([mdp, "report", copy], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            named = os.path.join(copy, what) if what else copy
            if r.returncode == 0 or named not in r.stdout or os.path.exists(os.path.join(copy, "report.html")):
                fail("mdp report of a folder with {}: exit {}, {!r}".format(what or "nothing", r.returncode, r.stdout))
    print("{}: {} rows, {} tables, {} bytes, rebuilt byte for byte; bad folders refused".format(
        d, len(names), parser.tables, len(first)))


def browser_or_skip():
    required = os.environ.get("MDP_REQUIRE_BROWSER") == "1"
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        webdriver = None
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if webdriver is None or not chromium or not driver:
        print("SKIPPED: the browser tests need the Debian packages " + PACKAGES + " (make deps)")
        sys.exit(1 if required else SKIP)
    o = webdriver.ChromeOptions()
    o.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1000",
              "--allow-file-access-from-files"):
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(driver), options=o)


def console_errors(b):
    return [e for e in b.get_log("browser") if e.get("level") == "SEVERE"]


def not_blank(png):
    from PIL import Image
    img = Image.open(io.BytesIO(png)).convert("RGB")
    colours = img.getcolors(maxcolors=1 << 24)
    top = max(c for c, _ in colours)
    share = top / (img.width * img.height)
    if len(colours) < 16 or share > 0.97:
        fail("blank screenshot: {} colours, the commonest on {:.1%} of the pixels".format(len(colours), share))
    return len(colours), share


def check_compare(b, d):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select
    res = json.load(open(os.path.join(d, "results.json")))
    b.get("file://" + os.path.abspath(os.path.join(d, "report.html")))
    if b.execute_script("return document.body.dataset.ready") != "true":
        fail("the page's script did not finish")
    errors = console_errors(b)
    if errors:
        fail("console errors: {}".format(errors))
    rows = b.find_elements(By.CSS_SELECTOR, "#results-table tbody tr")
    if len(rows) != len(res["controllers"]):
        fail("{} table rows for {} results.json rows".format(len(rows), len(res["controllers"])))
    # Sorting by the objective (ungrouped): the rows in order of its values, then the other way.
    b.find_element(By.ID, "group-by-kind").click()
    heads = b.find_elements(By.CSS_SELECTOR, "#results-table thead th")
    col = [h.text.split(" (")[0] for h in heads].index(res["rank_by"])
    values = lambda: b.execute_script(
        "return Array.from(document.querySelectorAll('#results-table tbody tr')).map("
        "r => parseFloat(r.cells[arguments[0]].dataset.v));", col)
    heads[col].click()
    down = values()
    heads[col].click()
    up = values()
    if down != sorted(down, reverse=True) or up != sorted(up) or sorted(down) != sorted(r[res["rank_by"]] for r in res["controllers"]):
        fail("sorting by {}: {} then {}".format(res["rank_by"], down, up))
    # Two rows picked: one difference per test scenario, in the table and in the chart.
    names = [r["name"] for r in res["controllers"]]
    Select(b.find_element(By.ID, "pick-a")).select_by_index(0)
    Select(b.find_element(By.ID, "pick-b")).select_by_index(len(names) - 1)
    n = res["scenarios"]
    got = len(b.find_elements(By.CSS_SELECTOR, "#diff-table tbody tr"))
    points = b.execute_script("const c = window.mdpReport.charts['diff-chart']; return c ? c.data.datasets[0].data.length : -1;")
    if b.find_elements(By.ID, "no-charts"):  # an mdp built without Chart.js: the table only, and said so
        print("this mdp carries no Chart.js (npm unreachable when it was configured): the chart is not checked")
        points = n
    if got != n or points != n:
        fail("{} differences in the table, {} in the chart, for {} test scenarios".format(got, points, n))
    x = Select(b.find_element(By.ID, "pick-x"))
    if len(x.options) > 1:  # against a start variable
        x.select_by_index(1)
        if len(b.find_elements(By.CSS_SELECTOR, "#diff-table tbody tr")) != n:
            fail("against a start variable: not one difference per scenario")
    errors = console_errors(b)
    if errors:
        fail("console errors after use: {}".format(errors))
    remote = b.execute_script("return Array.from(document.querySelectorAll('[src],[href]')).map("
                              "e => e.getAttribute('src') || e.getAttribute('href')).filter(u => /^\\s*(https?:)?\\/\\//i.test(u));")
    if remote:
        fail("src/href to the network in the live page: {}".format(remote[:5]))
    b.execute_script("window.scrollTo(0, 0)")
    colours, share = not_blank(b.get_screenshot_as_png())
    print("{}: {} rows, sorted both ways, {} differences, screenshot {} colours ({:.0%} the commonest)".format(
        d, len(rows), n, colours, share))


def load_clean(b, page):
    """Loads `page` from file://: its script finishes and the console has no error."""
    b.get("file://" + os.path.abspath(page))
    if b.execute_script("return document.body.dataset.ready") != "true":
        fail(page + ": the page's script did not finish")
    errors = console_errors(b)
    if errors:
        fail("{}: console errors: {}".format(page, errors))


def check_other(b, page):
    load_clean(b, page)
    not_blank(b.get_screenshot_as_png())
    print(page + ": loaded, no console error")


def check_fit(b, d):
    """An `mdp fit` folder's page: it loads without console errors, its parameters table has one row per
    fit.json parameter, the cost chart is drawn, the screenshot is not blank."""
    page = os.path.join(d, "report.html")
    load_clean(b, page)
    params = json.load(open(os.path.join(d, "fit.json")))["parameters"]
    rows = b.execute_script("return Array.from(document.querySelectorAll('#fit-parameters tbody tr'))"
                            ".map(function (r) { return r.cells[0].textContent; })")
    if rows != [p["key"] for p in params]:
        fail("{}: parameters table rows {} != fit.json's {}".format(page, rows, [p["key"] for p in params]))
    if b.execute_script("return !!document.getElementById('fit-cost-chart') && "
                        "!(window.mdpReport && window.mdpReport.charts['fit-cost-chart'])"):
        fail(page + ": the cost chart was not drawn")
    colours, share = not_blank(b.get_screenshot_as_png())
    print("{}: {} parameter rows, no console error, screenshot {} colours ({:.0%} the commonest)".format(
        page, len(rows), colours, share))


def browser_cpu_seconds(root):
    """CPU seconds (user + system) of process `root` and every process under it (chromedriver, Chromium)."""
    children, total = {}, 0.0
    for p in os.listdir("/proc"):
        try:
            with open("/proc/{}/stat".format(p)) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(p))
        except (OSError, ValueError, IndexError):
            pass
    todo, tick = [root], os.sysconf("SC_CLK_TCK")
    while todo:
        pid = todo.pop()
        try:
            with open("/proc/{}/stat".format(pid)) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / tick
        except (OSError, ValueError, IndexError):
            pass
        todo += children.get(pid, [])
    return total


def measure(page, n):
    b = browser_or_skip()
    try:
        ready, load, cpu = [], [], []
        b.get("about:blank")
        for _ in range(n):
            c0 = browser_cpu_seconds(b.service.process.pid)
            b.get("file://" + os.path.abspath(page))
            cpu.append(1000 * (browser_cpu_seconds(b.service.process.pid) - c0))
            ready.append(float(b.execute_script("return document.body.dataset.readyMs")))
            load.append(b.execute_script("const t = performance.getEntriesByType('navigation')[0]; return t.loadEventEnd;"))
        errors = console_errors(b)
    finally:
        b.quit()
    print("{}: {:.2f} MB; script done after {:.0f} ms (median of {} loads; {:.0f} to {:.0f}), load event {:.0f} ms "
          "({:.0f} to {:.0f}); the browser's CPU per load {:.0f} ms ({:.0f} to {:.0f}); {} console errors; load average "
          "{:.1f}".format(page, os.path.getsize(page) / 1e6, sorted(ready)[n // 2], n, min(ready), max(ready),
                          sorted(load)[n // 2], min(load), max(load), sorted(cpu)[n // 2], min(cpu), max(cpu),
                          len(errors), os.getloadavg()[0]))


def screenshot(page, png, anchor):
    from PIL import Image
    b = browser_or_skip()
    try:
        b.set_window_size(1280, 820)
        b.get("file://" + os.path.abspath(page))
        if anchor:
            b.execute_script("document.getElementById(arguments[0]).scrollIntoView()", anchor)
        shot = b.get_screenshot_as_png()
    finally:
        b.quit()
    not_blank(shot)
    Image.open(io.BytesIO(shot)).convert("RGB").quantize(colors=128).save(png, optimize=True)
    print("wrote {} ({} bytes)".format(png, os.path.getsize(png)))


def main():
    if os.environ.get("MDP_SANITIZED") == "1":
        print("SKIPPED: report pages are checked in the Release tree only")
        sys.exit(SKIP)
    cmd = sys.argv[1]
    if cmd == "run":
        run(sys.argv[2], sys.argv[3], sys.argv[5:])
    elif cmd == "static":
        static(sys.argv[2], sys.argv[3])
    elif cmd == "browser":
        b = browser_or_skip()
        try:
            check_compare(b, sys.argv[2])
            for p in sys.argv[3:]:
                if os.path.exists(os.path.join(p, "fit.json")):
                    check_fit(b, p)
                else:
                    check_other(b, p)
        finally:
            b.quit()
    elif cmd == "screenshot":
        screenshot(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else None)
    elif cmd == "measure":
        measure(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 5)
    else:
        fail("unknown command " + cmd)


if __name__ == "__main__":
    main()
