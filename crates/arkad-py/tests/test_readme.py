"""The README's install line and its five-line Python example, executed."""

import contextlib
import io
import re

from conftest import ROOT


def python_section():
    text = (ROOT / "README.md").read_text()
    start = text.index("### Python")
    return text[start : text.index("\n## ", start)]


def test_install_line():
    assert "pip install ./crates/arkad-py" in python_section()


def test_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", python_section(), re.S)
    assert blocks, "no ```python block in the README's Python section"
    example = blocks[0]
    assert len(example.strip().splitlines()) == 5
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(example, "README.md", "exec"), {})
    assert out.getvalue().strip() == "converged (1000, 7)"
