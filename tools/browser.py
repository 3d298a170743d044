"""The headless browser of the browser tests: Debian's Chromium, driven by selenium.

    python -m tools.browser install     # apt-get install what is missing (make test runs it)
    python -m tools.browser check       # say what is there, exit 1 if anything is missing

The tests in ``tests/tools/test_browser.py`` open the built site and the
explorer notebook in JupyterLab in the system's Chromium (``/usr/bin/chromium``
with its ``/usr/bin/chromedriver``, Debian's ``chromium`` and
``chromium-driver``) and a Japanese font (``fonts-ipaexfont-gothic``, the
IPAexGothic of the handouts), so that a page's Japanese shows as it does on a
Japanese reader's machine rather than as empty boxes.  No browser is ever
downloaded: ``install`` uses the system's package manager (apt-get, as root or
through ``sudo -n``), and where that cannot be used it says so and exits 0,
and the browser tests skip with that reason.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = Path(os.environ.get("SERVO_Z_CHROMIUM", "/usr/bin/chromium"))
CHROMEDRIVER = Path(os.environ.get("SERVO_Z_CHROMEDRIVER", "/usr/bin/chromedriver"))
# Debian package -> what it provides, checked before installing
PACKAGES = {
    "chromium": "the browser",
    "chromium-driver": "its WebDriver",
    "fonts-ipaexfont-gothic": "a Japanese font",
}
ARTEFACTS = ROOT / "build" / "browser"


def japanese_font() -> bool:
    """Whether fontconfig knows a font with Japanese glyphs (the browser's fallback)."""
    fc_list = shutil.which("fc-list")
    if fc_list is None:
        return False
    out = subprocess.run([fc_list, ":lang=ja", "family"], capture_output=True, text=True)
    return bool(out.stdout.strip())


def missing() -> list[str]:
    """The Debian packages of :data:`PACKAGES` whose files are not there."""
    absent = []
    if not os.access(CHROMIUM, os.X_OK):
        absent.append("chromium")
    if not os.access(CHROMEDRIVER, os.X_OK):
        absent.append("chromium-driver")
    if not japanese_font():
        absent.append("fonts-ipaexfont-gothic")
    return absent


def _apt_prefix() -> list[str] | None:
    """``[]`` as root, ``["sudo", "-n"]`` with password-less sudo, else None."""
    if shutil.which("apt-get") is None:
        return None
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        return []
    sudo = shutil.which("sudo")
    if sudo and subprocess.run([sudo, "-n", "true"], capture_output=True).returncode == 0:
        return [sudo, "-n"]
    return None


def install() -> int:
    """Install the missing packages with apt-get; 0 when done or impossible (said), 1 on failure."""
    absent = missing()
    if not absent:
        print("browser tests: chromium, chromedriver and a Japanese font are installed")
        return 0
    prefix = _apt_prefix()
    if prefix is None:
        print(
            f"browser tests: {', '.join(absent)} missing and apt-get cannot be used here "
            "(not root, no password-less sudo, or no apt); install them with "
            f"`apt-get install {' '.join(absent)}` or the browser tests are skipped",
            file=sys.stderr,
        )
        return 0
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    command = [*prefix, "apt-get", "install", "-y", "--no-install-recommends", *absent]
    print("+", " ".join(command), flush=True)
    if subprocess.call(command, env=env):
        # a fresh machine has no package lists yet: fetch them once and try again
        subprocess.call([*prefix, "apt-get", "update", "-q"], env=env)
        if subprocess.call(command, env=env):
            print(f"browser tests: apt-get could not install {' '.join(absent)}", file=sys.stderr)
            return 1
    still = missing()
    if still:
        print(f"browser tests: still missing after apt-get: {', '.join(still)}", file=sys.stderr)
        return 1
    return 0


def skip_reason() -> str | None:
    """Why the browser tests cannot run here, or None when they can."""
    absent = missing()
    if not absent:
        return None
    return (
        f"{', '.join(absent)} not installed (`python -m tools.browser install`, "
        "which `make test` runs, installs them with apt-get where it can)"
    )


@contextlib.contextmanager
def chromium(width: int = 1280, height: int = 1000, lang: str = "en-US"):
    """A headless Chromium under selenium (the system's chromedriver); quit on exit."""
    from selenium import webdriver  # noqa: PLC0415  (only the browser tests need selenium)
    from selenium.webdriver.chrome.service import Service  # noqa: PLC0415

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for arg in (
        "--headless=new",
        "--no-sandbox",  # root in a container has no user namespace for the sandbox
        "--disable-dev-shm-usage",
        "--disable-gpu",
        "--no-first-run",
        "--disable-extensions",
        "--disable-background-networking",
        "--hide-scrollbars",
        f"--window-size={width},{height}",
        f"--lang={lang}",
        "--force-device-scale-factor=1",
    ):
        options.add_argument(arg)
    driver = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    driver.set_page_load_timeout(30)
    driver.set_script_timeout(30)
    try:
        yield driver
    finally:
        driver.quit()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.browser", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("action", choices=["install", "check"])
    args = parser.parse_args(argv)
    if args.action == "install":
        return install()
    reason = skip_reason()
    print(reason or "browser tests: everything is installed")
    return 1 if reason else 0


if __name__ == "__main__":
    sys.exit(main())
