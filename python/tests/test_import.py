"""Importing the package without its compiled part says what is missing and how to build it."""

import shutil
import subprocess
import sys

import hydroservo


def test_a_package_without_its_compiled_module_names_it_and_the_build(tmp_path):
    # The Python files alone, as configure leaves them in a tree where only the CLI was built.
    package = tmp_path / "hydroservo"
    shutil.copytree(hydroservo.__path__[0], package,
                    ignore=shutil.ignore_patterns("_core*", "__pycache__"))
    r = subprocess.run([sys.executable, "-c", "import hydroservo"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: hydroservo's compiled module _core is not in"), last
    assert str(package) in last and "--target _core" in last, last


def test_the_module_and_the_cli_carry_one_version(cli):
    # Both from the CMake project's version: a release that bumps one bumps the other.
    out = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == f"hydroservo {hydroservo.__version__}"
    assert all(part.isdigit() for part in hydroservo.__version__.split(".")), hydroservo.__version__
