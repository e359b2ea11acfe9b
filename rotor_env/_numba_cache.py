"""Point numba's on-disk cache at a folder keyed by a hash of this package's sources.

numba's ``cache=True`` keys each cached kernel on its own file only: a kernel that inlines a function from
another module (``inline="always"``, or a jitted callee compiled into it) keeps the old machine code after
that other module changes, until the cache is cleared. Keying the cache folder on the hash of every
``.py`` file of the package, subpackages included (``rotor_env/**/*.py``), makes a stale hit impossible, at the
price of one recompilation per source change.

The base folder is ``$NUMBA_CACHE_DIR`` if set (the Makefile sets ``.numba_cache/`` in the checkout), else
``~/.cache/rotor_env/numba``; the kernels go to ``<base>/<hash>``. This must run before numba compiles
anything, which ``rotor_env/__init__.py`` guarantees by importing it first.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def source_hash(root: Path | None = None) -> str:
    """16 hex digits of the SHA-256 over every ``.py`` file below ``root`` (default: this package), names and
    contents, in a fixed order."""
    h = hashlib.sha256()
    root = Path(__file__).parent if root is None else Path(root)
    for path in sorted(root.rglob("*.py")):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def configure() -> Path:
    base = os.environ.get("NUMBA_CACHE_DIR") or str(Path.home() / ".cache" / "rotor_env" / "numba")
    base_path = Path(base)
    if base_path.name == source_hash():          # already configured (e.g. inherited by a worker process)
        return base_path
    folder = base_path / source_hash()
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    try:                                          # numba already imported: its config was read already
        import sys

        if "numba" in sys.modules:
            sys.modules["numba"].config.CACHE_DIR = str(folder)
    except AttributeError:
        pass
    return folder
