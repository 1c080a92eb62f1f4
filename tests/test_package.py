"""The package itself: version from one place, the public names, the CLI's model command, the Eigen used."""

import importlib.metadata
import json
import os
import subprocess
import sys

import divecore
import divecore._core


def test_version_comes_from_pyproject():
    # pyproject.toml -> package metadata and (through CMake) the compiled library and its headers.
    assert divecore.__version__ == importlib.metadata.version("divecore")
    assert divecore._core.__version__ == divecore.__version__
    assert divecore._core.build_info["header_version"] == divecore.__version__


def test_public_names_exist():
    for name in divecore.__all__:
        assert hasattr(divecore, name), name


def test_built_against_eigen_3_4():
    info = divecore._core.build_info
    assert info["eigen_version"].startswith("3.4.")
    if os.environ.get("DIVECORE_REQUIRE_PYPI_EIGEN"):
        # CI builds in isolation and must have taken Eigen from the cmeel-eigen build requirement.
        assert "cmeel.prefix" in info["eigen_dir"], info


def test_cli_model_text_and_json():
    text = subprocess.run([sys.executable, "-m", "divecore", "model"], capture_output=True, text=True, check=True)
    assert "I_s (UU)" in text.stdout and "X (LU tilt)" in text.stdout
    out = subprocess.run(
        [sys.executable, "-m", "divecore", "model", "--format", "json"], capture_output=True, text=True, check=True
    )
    data = json.loads(out.stdout)
    assert abs(data["tilt_x"] - 0.147) < 5e-4  # eq:tilt, X ~ 0.147 printed to 3 decimals
    assert abs(data["tilt_y"] - 0.330) < 5e-4


def test_cli_rejects_unknown_command():
    out = subprocess.run([sys.executable, "-m", "divecore", "nonsense"], capture_output=True, text=True)
    assert out.returncode != 0
    assert "Traceback" not in out.stderr
