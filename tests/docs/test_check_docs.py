"""scripts/check_docs.py finds what it is for: a copy of the project's docs
passes, and one wrong number, one undocumented key or one unknown flag fails
it, naming the place."""
import os
import shutil
import subprocess

import pytest

SOURCE = os.environ["INCAL_SOURCE_DIR"]
BUILD = os.environ["INCAL_BUILD_DIR"]
CHECK = os.path.join(SOURCE, "scripts", "check_docs.py")


@pytest.fixture
def project(tmp_path):
    for d in ["configs", "docs", "examples", "benchmarks"]:
        shutil.copytree(os.path.join(SOURCE, d), tmp_path / d, symlinks=True)
    shutil.copy(os.path.join(SOURCE, "README.md"), tmp_path)
    for d in ["data", "scripts", "python", "cmake", "core", "plugins", "cli", "tests", "CMakeLists.txt"]:
        os.symlink(os.path.join(SOURCE, d), tmp_path / d)
    return tmp_path


def check(root, part):
    return subprocess.run(["/usr/bin/python3", CHECK, "--root", str(root), "--build", BUILD, "--only", part],
                          capture_output=True, text=True)


def edit(path, old, new):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def test_a_wrong_quoted_number_fails_the_run_check(project):
    assert check(project, "run").returncode == 0
    edit(project / "README.md", "0.5654      1.0513", "0.5654      1.0514")
    r = check(project, "run")
    assert r.returncode == 1 and "README.md" in r.stderr and "is not what the block above prints" in r.stderr


def test_a_failing_block_fails_the_run_check(project):
    edit(project / "docs" / "compare.md", "configs/compare.yaml  ", "configs/no-such.yaml  ")
    r = check(project, "run")
    assert r.returncode == 1 and "docs/compare.md" in r.stderr and "exit 2" in r.stderr


def test_an_undocumented_or_unshown_key_fails_the_keys_check(project):
    assert check(project, "keys").returncode == 0
    edit(project / "configs" / "fit.yaml", "  # max_mb: 4096", "  # max_megabytes: 4096")
    r = check(project, "keys")
    assert r.returncode == 1
    assert "'dataset.max_megabytes' is not in docs/formats.md" in r.stderr
    assert "'dataset.max_mb' is not shown in configs/fit.yaml" in r.stderr


def test_a_flag_missing_from_cli_md_fails_the_flags_check(project):
    assert check(project, "flags").returncode == 0
    edit(project / "docs" / "cli.md", " [--seed N]", "")
    r = check(project, "flags")
    assert r.returncode == 1 and "incal simulate: --seed is in --help but not here" in r.stderr
