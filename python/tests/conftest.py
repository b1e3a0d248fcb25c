# Shared set-up of the Python module's tests: where the CLI, the test data and
# a scratch folder are (ctest passes them as environment variables).
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TESTDATA = pathlib.Path(os.environ.get("VOLSKIN_TESTDATA", ROOT / "testdata"))
CLI = os.environ.get("VOLSKIN_CLI", str(ROOT / "build" / "bin" / "volskin"))


@pytest.fixture(scope="session")
def cli():
    if not os.path.exists(CLI):
        pytest.fail(f"the volskin CLI is not at {CLI} (set VOLSKIN_CLI)")

    def run(*args, check=True):
        r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"volskin {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}")
        return r
    return run


def read_report(path):
    """volume.csv as a list of dicts of floats (NaN for empty fields), exact_method as text."""
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = []
    for line in lines[1:]:
        row = {}
        for k, v in zip(header, line.split(",")):
            row[k] = v if k == "exact_method" else (float(v) if v else float("nan"))
        rows.append(row)
    return rows


def read_obj_positions(path):
    return [tuple(float(x) for x in line.split()[1:4])
            for line in pathlib.Path(path).read_text().splitlines() if line.startswith("v ")]


def same_files(a, b):
    """Every file of folder a byte for byte in b, and no other file."""
    a, b = pathlib.Path(a), pathlib.Path(b)
    names_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    names_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert names_a == names_b
    for n in names_a:
        assert (a / n).read_bytes() == (b / n).read_bytes(), f"{n} differs"
    return names_a
