import subprocess
import sys

import rockfrag


def test_version_matches_cli():
    out = subprocess.run([sys.executable, "-m", "rockfrag.cli", "--version"],
                         capture_output=True, text=True, check=True).stdout
    assert out.strip() == f"rockfrag {rockfrag.__version__}"
