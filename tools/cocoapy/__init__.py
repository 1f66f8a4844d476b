"""cocoapy: reading cocoa's outputs and inputs in Python (Debian's
/usr/bin/python3 with numpy, h5py, astropy).

    from cocoapy import read_csv, read_prm, read_fits, read_h5, read_json, Run

* read_csv   a CSV with a header line of names -> {column: numpy array}
* read_prm   a deal.II parameter file -> {"Section/Sub/Name": "value"}
* read_fits  a FITS image (astropy.io.fits) -> (pixels, header dict)
* read_h5    an HDF5 file -> {"group/dataset": numpy array}, its root attributes
* read_json  a JSON result file (provenance and all) -> dict
* write_json a dict as a JSON result (NaN as null, with "provenance": the
             cocoa file it was computed from, the time, the script)
* Run        the folders of one pipeline run and each stage's parameters

Every reader raises CocoaReadError naming the file (and the line or the
entry) for input it cannot read. The tools/ scripts put tools/ on sys.path
and import from here."""
from .errors import CocoaReadError
from .tables import read_csv
from .prm import read_prm
from .fits import read_fits
from .hdf5 import read_h5, h5_bytes
from .results import Run, read_json
from .jsonio import parameters_hash, provenance, write_json

__all__ = ["CocoaReadError", "read_csv", "read_prm", "read_fits", "read_h5", "read_json", "write_json", "provenance",
           "parameters_hash", "Run"]
