"""Every ```python block of docs/python.md runs as written, in a fresh interpreter in a
temporary folder, and prints what its ``# prints: ...`` lines say; with mypy installed,
``mypy --strict`` passes on each. A block that imports OMPL skips without OMPL's wheel."""

import importlib.util
import pathlib
import re
import subprocess
import sys

import pytest

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md"


def blocks():
    text = DOC.read_text()
    found = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    return [pytest.param(code, id=f"block{i + 1}") for i, code in enumerate(found)]


def test_the_page_has_python_blocks():
    assert len(blocks()) >= 3


def needs_ompl(code: str) -> bool:
    return re.search(r"^\s*(from|import) ompl\b", code, flags=re.M) is not None


@pytest.mark.parametrize("code", blocks())
def test_block_runs_as_written(code, tmp_path):
    if needs_ompl(code) and importlib.util.find_spec("ompl") is None:
        pytest.skip("OMPL's wheel (ompl==2.0.1) is not installed in this environment")
    (tmp_path / "block.py").write_text(code)
    p = subprocess.run([sys.executable, "block.py"], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    out = p.stdout.splitlines()
    for want in re.findall(r"^# prints: (.*)$", code, flags=re.M):
        assert want.strip() in out, (want, out)


@pytest.mark.parametrize("code", blocks())
def test_block_passes_mypy_strict(code, tmp_path):
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed in this environment")
    if needs_ompl(code) and importlib.util.find_spec("ompl") is None:
        pytest.skip("OMPL's wheel (ompl==2.0.1) is not installed in this environment")
    (tmp_path / "block.py").write_text(code)
    # OMPL's wheel has no type information; qrrt's own modules are checked strictly.
    (tmp_path / "mypy.ini").write_text("[mypy]\nstrict = True\n\n[mypy-ompl.*]\nignore_missing_imports = True\n")
    p = subprocess.run([sys.executable, "-m", "mypy", "--config-file", "mypy.ini", "--no-incremental",
                        "block.py"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-1000:]
