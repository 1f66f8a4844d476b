#!/usr/bin/python3
"""The XDMF files beside cocoa's HDF5 time series open in ParaView's own
reader and show the HDF5 data: for each .xmf given (or found under the
folders given), ParaView's "XDMF Reader" (Xdmf 2) reports the file's time
steps, and at the first, a middle and the last step the points and every
point array equal the HDF5 datasets the .xmf names (read with h5py,
independently of ParaView). ParaView 5.11's Xdmf3 readers do not show
hyperslab-referenced data ("Skipping unrecognized array type [None]", no
points; tried with NumberType on every item and rank-3 slab dimensions),
so they are not the reader for these files: doc/exchange.md says so.

usage: check_xdmf_paraview.py PATH... (an .xmf, or a folder searched for them)
Needs Debian's python3-paraview (tools/setup installs it)."""
import glob
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

try:
    from paraview import servermanager, simple
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    sys.exit(f"check_xdmf_paraview: ParaView's Python modules are missing ({e}); tools/setup installs python3-paraview")

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def expected(xmf):
    """From the .xmf text and h5py: the times, and per step the HDF5 dataset
    (and hyperslab index) of the geometry and of each attribute."""
    root = ET.parse(xmf).getroot()
    steps = []
    for g in root.iter("Grid"):
        if g.get("GridType") != "Uniform":
            continue
        t = float(g.find("Time").get("Value"))
        items = {"__points__": g.find("Geometry/DataItem")}
        for a in g.findall("Attribute"):
            items[a.get("Name")] = a.find("DataItem")
        steps.append((t, items))
    return steps


def h5_values(xmf, item, k):
    """What step @p k must show of the dataset an .xmf DataItem names, read
    with h5py: row k of a time series (a hyperslab), the whole of a constant
    one; and the times of the series (the group's 'time' or 'time_s')."""
    per_time = item.get("ItemType") == "HyperSlab"
    src = item.findall("DataItem")[1] if per_time else item
    fname, dset = src.text.strip().split(":", 1)
    with h5py.File(os.path.join(os.path.dirname(xmf), fname), "r") as f:
        if dset not in f:
            raise KeyError(f"{xmf}: the HDF5 file {fname} has no dataset {dset}")
        d = f[dset]
        if [int(x) for x in src.get("Dimensions").split()] != list(d.shape):
            raise ValueError(f"{xmf}: {dset} is {d.shape} in {fname}, the .xmf says {src.get('Dimensions')}")
        if not per_time:
            return d[:], None
        group = dset.strip("/").rpartition("/")[0]
        tname = next((g + n for g in ([group + "/"] if group else [""]) for n in ("time", "time_s") if g + n in f), None)
        return d[k], (f[tname][:] if tname else None)


def dataset_of(output):
    """The one point set of a reader's output (a plain data set or a one-block composite)."""
    if output.IsA("vtkCompositeDataSet"):
        it = output.NewIterator()
        it.InitTraversal()
        blocks = []
        while not it.IsDoneWithTraversal():
            blocks.append(it.GetCurrentDataObject())
            it.GoToNextItem()
        return blocks[0] if len(blocks) == 1 else None
    return output


def same(a, b):
    a, b = np.asarray(a, float).reshape(-1), np.asarray(b, float).reshape(-1)
    if a.shape != b.shape:
        return False
    both_nan = np.isnan(a) & np.isnan(b)
    return bool(np.all(both_nan | np.isclose(a, b, rtol=1e-12, atol=0)))


def check_file(xmf):
    steps = expected(xmf)
    times = np.array([t for t, _ in steps])
    name = os.path.relpath(xmf)
    for reader in ("XDMFReader",):
        r = getattr(simple, reader)(FileName=xmf) if reader != "XDMFReader" else simple.XDMFReader(FileNames=[xmf])
        r.UpdatePipelineInformation()
        tv = np.array(r.TimestepValues if len(steps) > 1 else [times[0]], float).reshape(-1)
        check(len(tv) == len(times) and np.allclose(tv, times, rtol=1e-12),
              f"{name}, {reader}: {len(tv)} time steps, the .xmf has {len(times)} ({times[0]:g} .. {times[-1]:g} s)")
        for k in sorted({0, len(steps) // 2, len(steps) - 1}):
            t, items = steps[k]
            r.UpdatePipeline(t)
            ds = dataset_of(servermanager.Fetch(r))
            if ds is None or ds.GetNumberOfPoints() == 0:
                check(False, f"{name}, {reader}: no points at step {k}")
                continue
            pts = vtk_to_numpy(ds.GetPoints().GetData())
            xyz, h5t = h5_values(xmf, items["__points__"], k)
            if h5t is not None:
                check(len(h5t) == len(times) and np.allclose(h5t, times, rtol=1e-12, atol=0),
                      f"{name}: the .xmf's times are the HDF5 file's")
            check(same(pts, xyz), f"{name}, {reader}, step {k} (t = {t:g} s): {len(pts)} points at the HDF5 positions")
            bad = []
            for n, item in items.items():
                if n == "__points__":
                    continue
                arr = ds.GetPointData().GetArray(n)
                if arr is None or not same(vtk_to_numpy(arr), h5_values(xmf, item, k)[0]):
                    bad.append(n)
            check(not bad, f"{name}, {reader}, step {k}: {len(items) - 1} point arrays equal the HDF5 datasets"
                  + (f" (differ or missing: {', '.join(bad)})" if bad else ""))
        simple.Delete(r)


def main():
    files = []
    for p in sys.argv[1:]:
        files += sorted(glob.glob(os.path.join(p, "**", "*.xmf"), recursive=True)) if os.path.isdir(p) else [p]
    if not files:
        sys.exit("check_xdmf_paraview: no .xmf files in " + ", ".join(sys.argv[1:]))
    for f in files:
        check_file(f)
    print(f"{len(files)} XDMF file(s); {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
