"""make docs: the HTML site builds without a warning and documents every public name."""

import pytest

import derivations
from tools import build_site

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs") / "site"
    return out


def test_site_builds_without_warnings_and_documents_the_api(site, capfd):
    assert build_site.main(["--out", str(site)]) == 0
    captured = capfd.readouterr()
    assert "WARNING" not in captured.err and "ERROR" not in captured.err, captured.err
    html = "".join(p.read_text(encoding="utf-8") for p in (site / "api").glob("*.html"))
    # every exported name under the path users import it from (tests/test_api_reference.py
    # checks the sources; this checks that the entries render)
    missing = [n for n in derivations.__all__ if f'id="derivations.{n}"' not in html]
    assert not missing, f"no API entry for {missing}"
    cli = (site / "api" / "cli.html").read_text(encoding="utf-8")
    for option in ("--batch", "--format", "--lang", "--strict"):
        assert f'id="cmdoption-servo-z-analyse{option[1:]}"' in cli, option
    for nb in ("01_pulse_transfer_function", "04_experiment", "05_errata"):
        page = (site / "notebooks" / f"{nb}.html").read_text(encoding="utf-8")
        assert "<img" in page or nb == "05_errata"
        assert "パルス伝達関数" in page or "実験" in page or "正誤" in page
    assert (site / "_static" / "mathjax" / "tex-chtml.js").is_file()
    assert "https://cdn" not in (site / "notebooks" / "02_stability.html").read_text(
        encoding="utf-8"
    )


def test_failed_build_keeps_no_partial_site(tmp_path, monkeypatch):
    out = tmp_path / "site"
    monkeypatch.setattr(build_site, "ROOT", tmp_path)
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "conf.py").write_text("extensions = []\n")
    (tmp_path / "docs" / "index.rst").write_text("Title\n=====\n\n.. toctree::\n\n   missing\n")
    (tmp_path / "notebooks").mkdir()
    assert build_site.main(["--out", str(out)]) == 1
    assert not out.exists() and not (tmp_path / "site.partial").exists()
