"""The command line: bundled runs by default, a user's file, and bad input."""

import shutil

from derivations.lab.analyse import main
from derivations.lab.runs import data_directory


def test_bundled_runs(capsys, tmp_path):
    assert main(["--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "controller scaling K_c [V/deg]" in out and "stable for g < 0.60" in out
    assert "table7_g2.1_T0.5" in out and "did not settle" in out
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert len(pngs) == 6 and pngs[0] == "table2_g1.0_T0.02.png"
    assert not list(tmp_path.glob("*.tmp"))


def test_users_file_with_metadata_from_options(capsys, tmp_path):
    src = data_directory() / "table6_g2.1_T0.1.csv"
    mine = tmp_path / "group3.csv"
    shutil.copy(src, mine)  # no sidecar: options give it
    code = main(
        [
            str(mine),
            "--gain",
            "2.1",
            "--period",
            "0.1",
            "--reference",
            "60",
            "--out",
            str(tmp_path / "fig"),
        ]
    )
    assert code == 0
    out = capsys.readouterr().out
    assert "group3" in out and (tmp_path / "fig" / "group3.png").is_file()
    assert "prior" in out or "unsaturated samples" in out


def test_bad_file_exits_2_naming_file_and_line(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,voltage,angle\n0,0,0\n0.1,x,1\n", encoding="utf-8")
    code = main([str(bad), "--gain", "1", "--period", "0.1", "--reference", "60", "--no-figures"])
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "bad.csv:3: voltage 'x' is not a number" in err


def test_period_option_keeps_the_sidecars_log_interval(capsys):
    run = data_directory() / "table2_g1.0_T0.02.csv"  # logged every 0.1 s at T = 0.02 s
    assert main([str(run), "--period", "0.02", "--no-figures"]) == 0
    assert "table2_g1.0_T0.02" in capsys.readouterr().out


def test_borrowed_saturation_is_marked_prior(capsys, tmp_path):
    mine = tmp_path / "calm.csv"
    shutil.copy(data_directory() / "table3_g1.0_T0.1.csv", mine)  # never saturates
    assert (
        main([str(mine), "--gain", "1", "--period", "0.1", "--reference", "60", "--no-figures"])
        == 0
    )
    out = capsys.readouterr().out
    assert "prior (no clipped positive voltage in these runs)" in out
