"""The README's install line, its five-line Python example and its collision example, executed."""

import contextlib
import io
import os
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


def test_collision_example_runs():
    """The second block after the first (it uses `arkad` and `np`), from the repository root
    (its path is the vendored panda description)."""
    first, second = re.findall(r"```python\n(.*?)```", python_section(), re.S)[:2]
    scope, out = {}, io.StringIO()
    cwd = os.getcwd()
    try:
        os.chdir(ROOT)
        with contextlib.redirect_stdout(out):
            exec(compile(first, "README.md", "exec"), scope)
            exec(compile(second, "README.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    assert out.getvalue().strip().splitlines()[-1] == "False 20"
    assert scope["hits"].shape == (1000,) and scope["grads"].shape == (1000, 7)
    assert scope["hits"].any() and not scope["hits"].all()
