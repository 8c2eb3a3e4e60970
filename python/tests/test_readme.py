"""The README's Python script is examples/python_quickstart.py, which ctest runs."""

import re


def test_the_readme_holds_the_quickstart_verbatim(source_dir):
    readme = (source_dir / "README.md").read_text()
    section = readme.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert blocks == [(source_dir / "examples" / "python_quickstart.py").read_text()]
