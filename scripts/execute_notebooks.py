"""Execute the notebooks and store their outputs in place, so they read without running.

Usage: ``python scripts/execute_notebooks.py [notebooks/x.ipynb ...]`` (default: every notebook
in notebooks/). Each runs top to bottom in a fresh kernel from the notebooks/ folder with
single-threaded BLAS and the Agg backend; a cell that raises stops that notebook (nothing is
written for it). ``tests/test_notebook_outputs.py`` checks what is stored.
"""

import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]


def execute(path: Path, timeout: int = 1800) -> float:
    nb = nbformat.read(path, as_version=4)
    t0 = time.perf_counter()
    NotebookClient(nb, timeout=timeout, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    nbformat.write(nb, path)
    return time.perf_counter() - t0


def main(argv: list[str]) -> int:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    # forced, not defaulted: an exported MPLBACKEND=Agg (as for the test suite) would store the
    # notebooks without their figures
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    paths = [Path(a) for a in argv] or sorted((ROOT / "notebooks").glob("*.ipynb"))
    failed = 0
    for p in paths:
        try:
            print(f"{p.name}: {execute(p):.0f} s", flush=True)
        except Exception as err:  # noqa: BLE001 - report and go on with the next notebook
            failed += 1
            print(f"{p.name}: FAILED: {type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}",
                  flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
