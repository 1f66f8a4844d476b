"""HDF5 result files (h5py)."""
from .errors import CocoaReadError


def read_h5(path, names=None):
    """({"group/dataset": numpy array}, {root attribute: value}) of an HDF5
    file, every dataset or those in @p names (a missing one is an error
    naming it and the file)."""
    import h5py
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise CocoaReadError(f"{path}: not a readable HDF5 file ({e})")
    with f:
        if names is None:
            names = []
            f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
        out = {}
        for n in names:
            if n not in f:
                raise CocoaReadError(f"{path}: no dataset '{n}'")
            out[n] = f[n][()]
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    return out, attrs


def h5_bytes(path):
    """{"group/dataset": (dtype, shape, raw bytes)} of every dataset of an
    HDF5 file: two files with equal results are equal bit for bit (NaN
    included, which numpy's equality is not)."""
    data, _ = read_h5(path)
    return {n: (a.dtype.str, a.shape, a.tobytes()) for n, a in data.items()}
