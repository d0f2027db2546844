"""docs/examples/python_quickstart.py runs and prints what docs/python.md shows."""
import os
import subprocess
import sys


def test_quickstart_runs(source_dir):
    script = source_dir / "docs" / "examples" / "python_quickstart.py"
    done = subprocess.run([sys.executable, str(script)], cwd=source_dir, env=os.environ.copy(),
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "mean speed" in done.stdout
    assert "spectral radius" in done.stdout
