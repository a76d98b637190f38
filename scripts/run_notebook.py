"""Execute a notebook with nbclient (a real Jupyter kernel); fail on the first cell that raises.

    python scripts/run_notebook.py examples/notebook.ipynb [--output executed.ipynb]

The notebook runs in its own folder (``examples/``).  The committed notebook
keeps no outputs; ``--output`` writes the executed copy elsewhere, to look at.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import nbformat
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient

CELL_TIMEOUT_S = 300


def main() -> None:
    """Execute the notebook; exit nonzero if a cell fails."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebook", type=Path)
    parser.add_argument("--output", type=Path, help="write the executed notebook here")
    args = parser.parse_args()
    notebook = nbformat.read(args.notebook, as_version=4)
    with tempfile.TemporaryDirectory() as sockets:
        # The kernel's channels on local sockets (an absolute path: the kernel
        # runs in the notebook's folder), not on TCP ports.
        kernel = KernelManager(kernel_name="python3", transport="ipc", ip=f"{sockets}/kernel")
        client = NotebookClient(
            notebook,
            km=kernel,
            timeout=CELL_TIMEOUT_S,
            resources={"metadata": {"path": str(args.notebook.resolve().parent)}},
        )
        client.execute()
    cells = [cell for cell in notebook.cells if cell.cell_type == "code"]
    print(f"{args.notebook}: {len(cells)} code cells executed without error")
    if args.output is not None:
        nbformat.write(notebook, args.output)


if __name__ == "__main__":
    main()
