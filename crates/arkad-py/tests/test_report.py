"""arkad.report: the HTML report of `arkad report`, written from Python."""

import pytest

import arkad


def test_report_of_a_builtin(tmp_path):
    m = arkad.Model.builtin("planar2r")
    # Few samples and no timing: the page, not its statistics, is under test.
    path = arkad.report(m, tmp_path / "out", samples=200, bench_iters=0)
    assert path.endswith("index.html")
    page = (tmp_path / "out" / "index.html").read_text()
    assert "arkad report: planar2r" in page
    # The figures are inline SVG: the workspace and the trajectory at least.
    assert page.count("<svg") >= 2
    assert "--samples 200" in page


def test_report_of_a_parallel_robot(tmp_path):
    path = arkad.report("delta", tmp_path, samples=64, bench_iters=0)
    page = open(path).read()
    assert "arkad report: delta" in page and "<svg" in page


def test_report_errors(tmp_path):
    m = arkad.Model.builtin("planar2r")
    with pytest.raises(ValueError, match="--samples 3"):
        arkad.report(m, tmp_path, samples=3)
    with pytest.raises(ValueError, match="not a built-in parallel robot"):
        arkad.report("nope", tmp_path)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ValueError, match="cannot write the report"):
        arkad.report(m, blocker / "sub", samples=200, bench_iters=0)
