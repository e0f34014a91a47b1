# The README's Python example runs as written (from the root of the clone, as the README says).
import contextlib
import io
import os
import pathlib


def test_readme_example_runs(specs):
    root = pathlib.Path(specs).parent
    text = (root / "README.md").read_text()
    start = text.index("```python\n", text.index("## Python")) + len("```python\n")
    code = text[start:text.index("```", start)]
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(root)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert "Fraction(17, 25)" in out.getvalue() and "VALID" in out.getvalue()
