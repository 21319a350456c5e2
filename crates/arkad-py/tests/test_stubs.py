"""The type stubs list every public name of the module, and every public method of its classes."""

import ast
import pathlib

import arkad

STUBS = pathlib.Path(__file__).resolve().parents[1] / "python" / "arkad" / "__init__.pyi"


def stub_names():
    tree = ast.parse(STUBS.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            top.add(node.target.id)
        if isinstance(node, ast.ClassDef):
            members[node.name] = {
                n.name if isinstance(n, ast.FunctionDef) else n.target.id
                for n in node.body
                if isinstance(n, ast.FunctionDef)
                or (isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name))
            }
    return top, members


def test_every_name_has_a_stub():
    top, members = stub_names()
    public = {n for n in dir(arkad) if not n.startswith("_")} | {"__version__"}
    assert public - top == set()
    for cls, names in members.items():
        if cls == "ModelError":  # its methods are ValueError's
            continue
        have = {n for n in dir(getattr(arkad, cls)) if not n.startswith("_")}
        assert have - names == set(), cls
