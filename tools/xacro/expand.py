#!/usr/bin/env python3
"""Expands the test xacro files with ROS's own `xacro` (PyPI `xacro` 2.1.1), the oracle of
arkad's native expansion (crates/arkad/src/model/xacro/).

Run from anywhere:  python3 tools/xacro/expand.py
It makes a virtual environment under target/xacro-venv (once), installs xacro==2.1.1 there,
and writes each expansion next to the list in EXPANSIONS below, under tests/data/xacro/.

xacro 2.1.1 resolves $(find PKG) through the ROS 2 module ament_index_python, which is not
on PyPI: a stand-in module, written to target/xacro-stub/, maps the package names below to
folders of tests/data (as tests/data/robots/README.md describes).
"""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
VENV = ROOT / "target" / "xacro-venv"
STUB = ROOT / "target" / "xacro-stub"
XACRO_VERSION = "2.1.1"

# $(find PKG) -> folder, relative to tests/data.
PACKAGES = {
    "abb_irb140": "robots/xacro/abb_irb140_description",
    "kuka_kr3_support": "robots/xacro/kuka_description/kuka_kr3",
    "kuka_resources": "robots/xacro/kuka_description/kuka_resources",
    "arkad_fixtures": "xacro/arkad_fixtures",
}

# (input, output, xacro arguments), relative to tests/data.
EXPANSIONS = [
    ("robots/xacro/abb_irb140_description/urdf/irb140.xacro", "xacro/expanded/irb140.urdf", []),
    ("robots/xacro/kuka_description/kuka_kr3/urdf/kr3r540.xacro", "xacro/expanded/kr3r540.urdf", []),
    ("robots/xacro/unimation_puma560_description/urdf/puma560_robot.urdf.xacro",
     "xacro/expanded/puma560_robot.urdf", []),
    ("xacro/arkad_fixtures/urdf/blocks.urdf.xacro", "xacro/arkad_fixtures/expanded/blocks.urdf", []),
    ("xacro/arkad_fixtures/urdf/conditionals.urdf.xacro", "xacro/arkad_fixtures/expanded/conditionals.urdf", []),
    ("xacro/arkad_fixtures/urdf/element_attribute.urdf.xacro",
     "xacro/arkad_fixtures/expanded/element_attribute.urdf", []),
    ("xacro/arkad_fixtures/urdf/args.urdf.xacro", "xacro/arkad_fixtures/expanded/args.urdf", []),
    ("xacro/arkad_fixtures/urdf/args.urdf.xacro", "xacro/arkad_fixtures/expanded/args_given.urdf",
     ["robot_name:=given", "prefix:=left_", "arm_length:=0.7", "with_tool:=true"]),
    ("xacro/arkad_fixtures/urdf/namespaces.urdf.xacro", "xacro/arkad_fixtures/expanded/namespaces.urdf", []),
]


def ensure_venv():
    python = VENV / "bin" / "python"
    if not python.exists():
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
    subprocess.run([str(python), "-m", "pip", "install", "-q", f"xacro=={XACRO_VERSION}"], check=True)
    return python


def write_stub():
    package = STUB / "ament_index_python"
    package.mkdir(parents=True, exist_ok=True)
    (package / "__init__.py").write_text("")
    mapping = {name: str(DATA / folder) for name, folder in PACKAGES.items()}
    (package / "packages.py").write_text(textwrap.dedent(f"""\
        # Stand-in for ROS 2's ament_index_python, written by tools/xacro/expand.py.
        class PackageNotFoundError(KeyError):
            pass

        _PACKAGES = {mapping!r}

        def get_package_share_directory(name):
            try:
                return _PACKAGES[name]
            except KeyError:
                raise PackageNotFoundError(name)
        """))


def main():
    python = ensure_venv()
    write_stub()
    env = dict(os.environ, PYTHONPATH=str(STUB))
    for source, output, args in EXPANSIONS:
        out = DATA / output
        out.parent.mkdir(parents=True, exist_ok=True)
        result = subprocess.run(
            [str(VENV / "bin" / "xacro"), str(DATA / source), *args],
            env=env, capture_output=True, text=True)
        if result.returncode != 0:
            sys.exit(f"{source}: xacro failed:\n{result.stderr}")
        if result.stderr.strip():
            print(f"{source}: {result.stderr.strip()}", file=sys.stderr)
        # The banner names the input by its absolute path: keep it relative to the repository.
        out.write_text(result.stdout.replace(str(ROOT) + "/", ""))
        print(f"{output}: {len(result.stdout)} bytes")


if __name__ == "__main__":
    main()
