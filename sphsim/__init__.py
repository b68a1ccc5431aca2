"""sphsim: Smoothed Particle Hydrodynamics for marine free-surface flows (2D)."""

import os as _os

# A result file is opened, appended and closed by the run at every write; with HDF5's file
# locking, a user's xarray session holding the file open would make that open fail and stop
# the run. Must be set before the HDF5 library loads.
if not _os.environ.get("HDF5_USE_FILE_LOCKING"):
    _os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"

__version__ = "0.1.0"

KEEP_CACHES = 3


def _numba_cache_dir():
    """Put numba's compiled loops in a cache directory named by a hash of this package's
    source. Numba checks a cached function against its own file's timestamp only, so a loop
    that inlines a helper from another module (every loop inlines kernels.py) would keep its
    old machine code after that module changed; a new directory per source version makes any
    change recompile everything once. The three most recent directories are kept. A
    NUMBA_CACHE_DIR set by the user is left as it is."""
    import hashlib
    import shutil
    import sys
    from pathlib import Path

    if _os.environ.get("NUMBA_CACHE_DIR"):
        return
    pkg = Path(__file__).resolve().parent
    h = hashlib.sha1()
    for p in sorted(pkg.rglob("*.py")):
        h.update(str(p.relative_to(pkg)).encode())
        h.update(p.read_bytes())
    base = Path(_os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "sphsim"
    target = base / f"numba-{h.hexdigest()[:16]}"
    try:
        target.mkdir(parents=True, exist_ok=True)
        if not _os.access(target, _os.W_OK):
            return
        target.touch()
        old = sorted((d for d in base.glob("numba-*") if d.is_dir()),
                     key=lambda d: d.stat().st_mtime, reverse=True)[KEEP_CACHES:]
        for d in old:
            shutil.rmtree(d, ignore_errors=True)
    except OSError:
        return
    if "numba" in sys.modules:
        import numba
        numba.config.CACHE_DIR = str(target)
    _os.environ["NUMBA_CACHE_DIR"] = str(target)


_numba_cache_dir()
