"""FITS images (the photometry's synthetic images) through astropy."""
from .errors import CocoaReadError


def read_fits(path):
    """(pixels as a float numpy array [ny, nx], row 0 the bottom row; the
    primary header as a dict) of a FITS file's primary 2-D image."""
    from astropy.io import fits
    try:
        with fits.open(path) as hdul:
            data, header = hdul[0].data, dict(hdul[0].header)
    except OSError as e:
        raise CocoaReadError(f"{path}: not a readable FITS file ({e})")
    if data is None or data.ndim != 2:
        raise CocoaReadError(f"{path}: the primary HDU holds no 2-D image")
    return data.astype(float), header
