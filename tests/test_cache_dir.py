"""Numba's compiled loops go to a cache directory named by a hash of the package source
(sphsim/__init__.py), so an edited source never reuses machine code compiled from the old one;
a NUMBA_CACHE_DIR set by the user is respected."""

import os
import re
import subprocess
import sys

from tests.conftest import ROOT

PROBE = "import os, sphsim; print(os.environ['NUMBA_CACHE_DIR'])"


def _cache_dir(env):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"} | env
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                         env=env, cwd=ROOT, check=True)
    return out.stdout.strip()


def test_cache_dir_is_named_by_the_source_hash(tmp_path):
    d = _cache_dir({"XDG_CACHE_HOME": str(tmp_path)})
    assert re.fullmatch(re.escape(str(tmp_path / "sphsim")) + r"/numba-[0-9a-f]{16}", d), d
    assert os.path.isdir(d)
    assert _cache_dir({"XDG_CACHE_HOME": str(tmp_path)}) == d  # same source, same directory


def test_old_cache_dirs_are_pruned_and_a_user_dir_is_kept(tmp_path):
    base = tmp_path / "sphsim"
    for k in range(5):
        (base / f"numba-old{k}").mkdir(parents=True)
        os.utime(base / f"numba-old{k}", (k, k))
    d = _cache_dir({"XDG_CACHE_HOME": str(tmp_path)})
    left = sorted(p.name for p in base.iterdir())
    assert len(left) == 3 and os.path.basename(d) in left and "numba-old4" in left
    mine = str(tmp_path / "mine")
    assert _cache_dir({"XDG_CACHE_HOME": str(tmp_path), "NUMBA_CACHE_DIR": mine}) == mine
