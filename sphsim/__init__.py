"""sphsim: Smoothed Particle Hydrodynamics for marine free-surface flows (2D)."""

import os as _os

# A result file is opened, appended and closed by the run at every write; with HDF5's file
# locking, a user's xarray session holding the file open would make that open fail and stop
# the run. Must be set before the HDF5 library loads.
if not _os.environ.get("HDF5_USE_FILE_LOCKING"):
    _os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"

__version__ = "0.1.0"
