"""The site and the explorer notebook in a real browser: headless Chromium (issue #24, item 8).

The built site (``python -m tools.build_site``) is served on a free port and
every page opened: its math must typeset without a MathJax error and leave no
raw TeX, every figure must load, the Japanese text must be drawn in a font
that has its glyphs (not as empty boxes), and the API and a notebook page
must show what they are for.  Then the explorer notebook runs in JupyterLab
(a copy in a temporary folder): all its cells, a drag of its gain slider,
and the figure must change, once, when the drag ends.  Screenshots go to
``build/browser/``.  Chromium, chromedriver and the Japanese font are Debian's
(``python -m tools.browser install``, run by ``make test``); without them the
tests skip, saying so.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import re
import secrets
import shutil
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

import pytest

from tools import browser, build_site

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
SHOTS = browser.ARTEFACTS
_reason = browser.skip_reason()
if _reason:
    pytest.skip(_reason, allow_module_level=True)
pytest.importorskip("selenium", reason="selenium is not installed (pinned in environment.txt)")

from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

# -- the site ------------------------------------------------------------------


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # no line per request in the test output
        pass


@pytest.fixture(scope="module")
def site(tmp_path_factory, lab_server):  # JupyterLab starts while the site builds
    # SERVO_Z_SITE=build/site: a site built already (while working on these tests)
    given = os.environ.get("SERVO_Z_SITE")
    if given:
        out = Path(given).resolve()
    else:
        out = tmp_path_factory.mktemp("browser") / "site"
        assert build_site.main(["--out", str(out)]) == 0
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(_Quiet, directory=str(out))
    )
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield out, f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def driver():
    SHOTS.mkdir(parents=True, exist_ok=True)
    with browser.chromium() as d:
        yield d


# MathJax done (or absent), then everything that went wrong on the page.
_PAGE_PROBLEMS = r"""
const done = arguments[arguments.length - 1];
const start = Date.now();
function problems() {
  const out = [];
  if (window.MathJax && MathJax.startup && MathJax.startup.document) {
    for (const item of MathJax.startup.document.math) {
      const mml = MathJax.startup.toMML(item.root);
      if (/<merror/.test(mml) || /mathcolor="red"/.test(mml)) out.push('math error: ' + item.math);
    }
  }
  for (const el of document.querySelectorAll('mjx-merror, [data-mjx-error]'))
    out.push('math error: ' + el.textContent.slice(0, 80));
  for (const el of document.querySelectorAll('.math'))
    if (!el.querySelector('mjx-container')) out.push('math not typeset: ' + el.textContent.slice(0, 80));
  // raw TeX left in the text (outside code and typeset math)
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT, {acceptNode(n) {
    return n.parentElement.closest('pre, code, script, style, textarea, mjx-container, .highlight, .math')
      ? NodeFilter.FILTER_REJECT : NodeFilter.FILTER_ACCEPT; }});
  for (let n; (n = walker.nextNode()); ) {
    const t = n.textContent;
    if (/\$[^$\s][^$]*\$|\\\(|\\\[|\\(frac|theta|mathrm|tag|left|right)\b/.test(t))
      out.push('raw TeX: ' + t.trim().slice(0, 80));
  }
  for (const img of document.images)
    if (!img.complete || img.naturalWidth === 0) out.push('figure not loaded: ' + img.getAttribute('src').slice(0, 80));
  return out;
}
function images() {
  for (const img of document.images) img.loading = 'eager';
  return Promise.all([...document.images].map(img => img.decode().catch(() => null)));
}
(function wait() {
  const mathjax = document.querySelector('script[src*="mathjax"]');
  if (mathjax && !(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
    if (Date.now() - start > 20000) return done(['MathJax did not start']);
    return setTimeout(wait, 50);
  }
  const typeset = mathjax ? MathJax.startup.promise : Promise.resolve();
  typeset.then(images).then(() => done(problems()), e => done(['MathJax failed: ' + e]));
})();
"""

# Whether the element's text font draws two different kanji differently, and
# differently from a character no font has: with no Japanese glyphs, all three
# are the same empty box ("tofu").
_TOFU = r"""
const font = getComputedStyle(arguments[0]).font;
const c = document.createElement('canvas');
c.width = 120; c.height = 60;
const ctx = c.getContext('2d');
function pixels(s) {
  ctx.clearRect(0, 0, c.width, c.height);
  ctx.font = font; ctx.fillStyle = '#000'; ctx.fillText(s, 4, 44);
  return ctx.getImageData(0, 0, c.width, c.height).data.join(',');
}
const a = pixels(arguments[1]), b = pixels(arguments[2]), none = pixels('\uE000');
return {font: font, distinct: a !== b, drawn: a !== none && b !== none};
"""


def _pages(out: Path) -> list[str]:
    return sorted(p.relative_to(out).as_posix() for p in out.rglob("*.html"))


def _shot(driver, name: str) -> Path:
    path = SHOTS / f"{name}.png"
    driver.save_screenshot(str(path))
    return path


def _open(driver, base: str, page: str) -> list[str]:
    driver.get(f"{base}/{page}")
    return driver.execute_async_script(_PAGE_PROBLEMS)


def test_every_page_typesets_its_math_and_loads_its_figures(site, driver):
    out, base = site
    pages = _pages(out)
    assert len(pages) > 10 and "notebooks/02_stability.html" in pages
    found = {}
    typeset = 0
    for page in pages:
        problems = _open(driver, base, page)
        if problems:
            found[page] = problems
        typeset += driver.execute_script("return document.querySelectorAll('mjx-container').length")
        _shot(driver, "site_" + page.removesuffix(".html").replace("/", "_"))
    assert not found, json.dumps(found, indent=1, ensure_ascii=False)
    assert typeset > 500  # the notebooks are full of math: MathJax really ran


def test_japanese_renders_in_a_font_with_its_glyphs(site, driver):
    _, base = site
    assert _open(driver, base, "notebooks/13_glossary.html") == []
    heading = driver.find_element(By.CSS_SELECTOR, "article h1")
    assert re.search(r"[\u3040-\u30ff\u4e00-\u9fff]", heading.text), heading.text  # 用語集
    table = driver.find_element(By.CSS_SELECTOR, "article table")
    cells = [c.text for c in table.find_elements(By.CSS_SELECTOR, "td")[:4]]
    assert any(re.search(r"[\u3040-\u30ff]", c) for c in cells), cells  # kana: the readings
    for element, a, b in ((heading, "用", "語"), (table, "ゲ", "イ")):
        rendered = driver.execute_script(_TOFU, element, a, b)
        assert rendered["distinct"] and rendered["drawn"], rendered
    _shot(driver, "japanese_glossary")


def test_the_api_page_looks_right(site, driver):
    _, base = site
    assert _open(driver, base, "api/core.html") == []
    functions = driver.find_elements(By.CSS_SELECTOR, "dl.py.function")
    assert len(functions) > 20
    entry = driver.find_element(By.ID, "derivations.closed_loop")
    assert entry.is_displayed() and "closed_loop(" in entry.text
    body = entry.find_element(By.XPATH, "./following-sibling::dd[1]").text
    assert (
        "see also" in body.lower()
        and "examples" in body.lower()
        and "characteristic_polynomial" in body
    )
    # cross-references between the entries, and the sidebar to the other pages
    links = driver.find_elements(
        By.CSS_SELECTOR, "article a.reference.internal[href*='#derivations.']"
    )
    assert len(links) > 10
    nav = driver.find_element(By.CSS_SELECTOR, ".sidebar-tree").text
    assert "The command line" in nav and "Presentation" in nav
    driver.execute_script("arguments[0].scrollIntoView({behavior: 'instant'})", entry)
    _shot(driver, "api_closed_loop")


def test_a_notebook_page_looks_right(site, driver):
    _, base = site
    assert _open(driver, base, "notebooks/04_experiment.html") == []
    title = driver.find_element(By.CSS_SELECTOR, "article h1").text
    assert title.startswith("4.") and "実験結果" in title
    figures = driver.find_elements(By.CSS_SELECTOR, "article .cell_output img")
    assert len(figures) >= 3
    shown = [f for f in figures if f.is_displayed() and f.size["width"] > 300]
    assert shown, "no figure shown at a readable size"
    driver.execute_script(
        "arguments[0].scrollIntoView({block: 'center', behavior: 'instant'})", shown[0]
    )
    _shot(driver, "notebook_04_figure")
    assert driver.find_elements(By.CSS_SELECTOR, "article table")  # the runs, Table 8
    assert len(driver.find_elements(By.CSS_SELECTOR, "mjx-container[display='true']")) >= 2
    headings = [h.text for h in driver.find_elements(By.CSS_SELECTOR, "article h2")]
    assert any(h.startswith("まとめ") for h in headings), headings
    code = driver.find_elements(By.CSS_SELECTOR, "article .cell_input pre")
    assert any(c.is_displayed() for c in code)  # the site is the code edition


# -- the explorer in JupyterLab ------------------------------------------------

EXPLORER = ROOT / "notebooks" / "06_explorer.ipynb"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def lab_server(tmp_path_factory):
    """jupyter lab --no-browser on a free port, with a token, over a copy of the explorer."""
    folder = tmp_path_factory.mktemp("lab")
    shutil.copyfile(EXPLORER, folder / EXPLORER.name)
    # no "official Jupyter news?" pop-up over the notebook, no "Select Kernel" dialog
    for extension, name, value in (
        ("apputils-extension", "notification", '{"fetchNews": "false", "checkForUpdates": false}'),
        ("notebook-extension", "tracker", '{"autoStartDefaultKernel": true}'),
    ):
        settings = folder / ".settings" / "@jupyterlab" / extension
        settings.mkdir(parents=True)
        (settings / f"{name}.jupyterlab-settings").write_text(value)
    port, token = _free_port(), secrets.token_hex(16)
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
        "JUPYTER_CONFIG_DIR": str(folder / ".config"),
        "JUPYTERLAB_SETTINGS_DIR": str(folder / ".settings"),
        "JUPYTERLAB_WORKSPACES_DIR": str(folder / ".workspaces"),
    }
    command = [
        sys.executable,
        "-m",
        "jupyter",
        "lab",
        "--no-browser",
        "--ip=127.0.0.1",
        f"--port={port}",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={folder}",
        "--LabApp.expose_app_in_browser=True",  # window.jupyterapp: the kernel's state
    ]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        command.append("--allow-root")
    log = (folder / "server.log").open("w")
    server = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)
    try:
        yield server, folder / "server.log", port, token
    finally:
        server.terminate()
        try:
            server.wait(15)
        except subprocess.TimeoutExpired:
            server.kill()
        log.close()


@pytest.fixture(scope="module")
def lab(lab_server):
    """The explorer's address in JupyterLab, once the server answers."""
    server, log, port, token = lab_server
    deadline = time.monotonic() + 120
    while True:
        assert server.poll() is None, log.read_text()
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status?token={token}", timeout=2)
            break
        except OSError:
            assert time.monotonic() < deadline, "jupyter lab did not start in 120 s"
            time.sleep(0.3)
    return f"http://127.0.0.1:{port}/lab/tree/{EXPLORER.name}?token={token}"


def _wait(driver, script: str, timeout: float, what: str, *args):
    deadline = time.monotonic() + timeout
    while True:
        value = driver.execute_script(script, *args)
        if value:
            return value
        if time.monotonic() > deadline:
            _shot(driver, "timeout")
            pytest.fail(f"{what}: not within {timeout:.0f} s (see {SHOTS / 'timeout.png'})")
        time.sleep(0.2)


# the notebook's kernel connected and idle, and no cell waiting to run
_IDLE = """
if (document.querySelector('.jp-Dialog')) return false;
const widget = window.jupyterapp && jupyterapp.shell.currentWidget;
const session = widget && widget.sessionContext && widget.sessionContext.session;
const kernel = session && session.kernel;
const busy = [...document.querySelectorAll('.jp-InputPrompt')].some(p => p.textContent.includes('*'));
return !!kernel && kernel.connectionStatus === 'connected' && kernel.status === 'idle' && !busy;
"""
_CHANGED = """
const img = document.querySelector('.widget-interact img');
return img !== null && img.src !== arguments[0];
"""
# the interactive view: its figure's image, and a count of redraws from now on
_WATCH = """
const view = document.querySelector('.widget-interact');
if (!view) return null;
const out = view.querySelector('.widget-output');
window.__redraws = 0;
new MutationObserver(records => {
  for (const r of records) for (const n of r.addedNodes)
    if (n.nodeType === 1 && (n.matches('img') || n.querySelector('img'))) window.__redraws++;
}).observe(out, {childList: true, subtree: true});
return out.querySelector('img').src;
"""


def test_the_explorer_in_jupyterlab(lab):
    SHOTS.mkdir(parents=True, exist_ok=True)
    with browser.chromium(1400, 1000) as driver:
        driver.get(lab)
        _wait(driver, _IDLE, 60, "the notebook with an idle kernel")
        # Run > Run All Cells, as a reader would
        driver.find_element(By.XPATH, "//li[contains(@class,'lm-MenuBar-item')][.='Run']").click()
        driver.find_element(
            By.CSS_SELECTOR, "li.lm-Menu-item[data-command='runmenu:run-all']"
        ).click()
        _wait(
            driver,
            "return document.querySelector('.widget-interact img') !== null",
            120,
            "the sliders and their figure",
        )
        _wait(driver, _IDLE, 60, "every cell run")
        errors = driver.find_elements(
            By.CSS_SELECTOR,
            ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']",
        )
        assert not [e.text for e in errors if "Error" in e.text], [e.text for e in errors]
        figures = driver.find_elements(By.CSS_SELECTOR, ".jp-OutputArea-output img")
        assert len(figures) >= 7  # 4 static grids, 2 views in seconds, the interactive one
        view = driver.find_element(By.CSS_SELECTOR, ".widget-interact")
        sliders = view.find_elements(By.CSS_SELECTOR, ".widget-slider")
        labels = [s.find_element(By.CSS_SELECTOR, "label").text for s in sliders]
        assert labels == ["g [1/s]", "T [s]", "d"], labels
        readout = sliders[0].find_element(By.CSS_SELECTOR, ".widget-readout")
        before_value = readout.text
        driver.execute_script("arguments[0].scrollIntoView({block: 'start'})", view)
        _shot(driver, "lab_explorer_before")
        before = driver.execute_script(_WATCH)
        # drag the gain's handle to the right in ten steps, as a hand would
        handle = sliders[0].find_element(By.CSS_SELECTOR, ".noUi-handle")
        drag = ActionChains(driver, duration=50).click_and_hold(handle)
        for _ in range(10):
            drag = drag.move_by_offset(8, 0).pause(0.1)
        drag.release().perform()
        assert readout.text != before_value
        _wait(driver, _CHANGED, 60, "a new figure after the drag", before)
        _wait(driver, _IDLE, 60, "the redraw done")
        time.sleep(1.0)  # any redraw still queued would arrive now
        redraws = driver.execute_script("return window.__redraws")
        _shot(driver, "lab_explorer_after")
    assert redraws >= 1
    cells = json.loads(EXPLORER.read_text(encoding="utf-8"))["cells"]
    cell = "".join([c for c in cells if c["cell_type"] == "code"][-1]["source"])  # the sliders'
    if not re.search(r"\bexplorer(_sliders)?\(", cell):
        pytest.xfail(
            f"06_explorer.ipynb builds its own sliders ({redraws} redraws for one drag): its "
            "last cell should call derivations.presentation.notebook.explorer(), whose sliders "
            "have continuous_update=False"
        )
    assert redraws == 1, f"{redraws} redraws for one drag: continuous_update=False is lost"
