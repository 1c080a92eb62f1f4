"""`divecore plot`: every figure through the CLI, the list, and errors as one line."""

import pytest

pytest.importorskip("matplotlib")

from divecore import plots
from divecore.cli import main


def test_list(capsys):
    assert main(["plot", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    # one line per figure: a name divecore plot takes, then its whole one-line description
    assert [line.split()[0] for line in lines] == list(plots.FIGURES)
    for line, figure in zip(lines, plots.FIGURES.values()):
        assert line.split(None, 1)[1] == figure.description
        assert len(line) <= 100 and not figure.description.endswith((",", ";", " (", "..."))


@pytest.mark.parametrize("suffix", ["png", "svg", "pdf"])
def test_plot_writes_a_file(tmp_path, capsys, suffix):
    out = tmp_path / f"E5tk.{suffix}"
    assert main(["plot", "E5tk", "--out", str(out), "--dpi", "40"]) == 0
    assert out.stat().st_size > 1000
    assert "wrote" in capsys.readouterr().out


def test_plot_other_dive(tmp_path):
    out = tmp_path / "ls.png"
    assert main(["plot", "Lsphereall", "--twists", "4", "--somersaults", "2.5", "--out", str(out), "--dpi", "40"]) == 0
    assert out.stat().st_size > 1000


def test_plot_errors(capsys):
    assert main(["plot", "nope"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is not one of" in err[0]
    assert main(["plot"]) == 1
    assert main(["plot", "E5tk", "--out", "figure.bmp"]) == 1


def test_plot_with_another_body(tmp_path):
    out = tmp_path / "model.png"
    assert main(["plot", "model", "--body", "frohlich-parts", "--out", str(out), "--dpi", "40"]) == 0
    assert out.stat().st_size > 1000
    assert main(["plot", "E5tk", "--body", "no-such-body", "--out", str(out)]) == 1
