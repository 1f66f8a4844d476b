#!/usr/bin/python3
"""The wave stage's ParaView snapshots open in ParaView's own readers and
show the wave field the stage computed.

For a wave stage folder (its wave.parameters.prm, wave_summary.json,
surface_history.h5 and snapshots/): snapshots.pvd lists one snapshot every
round('Snapshot interval' / dt) steps from step 0 to the last step;
ParaView's PVD reader reports those times; at
each of them ParaView's data set has the points and cells that the .vtu
pieces' headers announce (every rank's piece present), the arrays
displacement (3), velocity (3) and radial_velocity (1), radial_velocity =
velocity . x/|x| at every point (float32), every point within the body
(radius from the parameters), the field zero at t = 0 and not later; and
where the surface record covers the snapshot's time, ParaView's probe of the
snapshot at the buried receivers (the deepest level: inside the patches)
gives their velocity as surface_history.h5 records it (linear in time
between its samples), to --tolerance relative L2 (the patches interpolate
the degree-p field linearly within each of their subcells).

usage: check_snapshots_paraview.py WAVE_DIR [--tolerance REL] [--min-snapshots N]
Needs Debian's python3-paraview (tools/setup installs it)."""
import argparse
import glob
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
# The one-block unwrapping of ParaView's reader output, shared with the XDMF test.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from check_xdmf_paraview import dataset_of  # noqa: E402
from cocoapy import read_prm  # noqa: E402

try:
    from paraview import servermanager, simple
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    sys.exit(f"check_snapshots_paraview: ParaView's Python modules are missing ({e}); "
             "tools/setup installs python3-paraview")

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)
    return cond


def piece_sizes(folder, pvtu):
    """(points, cells, pieces) from the headers of the .vtu pieces a .pvtu
    names (read as text, independently of ParaView)."""
    root = ET.parse(os.path.join(folder, pvtu)).getroot()
    pieces = [p.get("Source") for p in root.iter("Piece")]
    points = cells = 0
    for p in pieces:
        if not os.path.exists(os.path.join(folder, p)):
            continue
        with open(os.path.join(folder, p), "rb") as f:
            head = f.read(4096).decode("latin-1")
        m = re.search(r'NumberOfPoints="(\d+)"\s+NumberOfCells="(\d+)"', head)
        if not m:
            raise ValueError(f"{p}: no NumberOfPoints/NumberOfCells in its header")
        points, cells = points + int(m.group(1)), cells + int(m.group(2))
    return points, cells, pieces


def array(ds, name):
    a = ds.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).astype(float)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("wave_dir")
    ap.add_argument("--tolerance", type=float, default=0.2)
    ap.add_argument("--min-snapshots", type=int, default=3)
    a = ap.parse_args()
    wave = a.wave_dir
    folder = os.path.join(wave, "snapshots")
    pvd = os.path.join(folder, "snapshots.pvd")
    if not os.path.exists(pvd):
        sys.exit(f"check_snapshots_paraview: no {pvd} (is 'Wave/Output/Snapshot interval' > 0?)")
    prm = read_prm(os.path.join(wave, "wave.parameters.prm"))
    interval = float(prm["Wave/Output/Snapshot interval"])
    radius = float(prm["System/Dimorphos/Radius"])
    summary = json.load(open(os.path.join(wave, "wave_summary.json")))
    dt, t_end, ranks = summary["time_step_s"], summary["end_time_s"], int(summary["n_ranks"])

    listed = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")]
    times = np.array([t for t, _ in listed])
    # the stage writes a snapshot every round(interval / dt) steps, from step 0
    # to the last step (src/wave/wave_solver.cc)
    every = max(1, int(np.floor(interval / dt + 0.5)))
    expected = dt * np.arange(0, int(summary["steps"]) + 1, every)
    check(len(times) == len(expected) and len(times) >= a.min_snapshots
          and np.allclose(times, expected, rtol=1e-5, atol=1e-12),
          f"snapshots.pvd lists {len(listed)} snapshots at {', '.join(f'{t:g}' for t in times)} s "
          f"(every {every} steps of {dt:.6g} s, the nearest to {interval:g} s, to step {int(summary['steps'])}: "
          f"{len(expected)}; at least {a.min_snapshots})")
    check(sorted(glob.glob(os.path.join(folder, "*.tmp*"))) == [], "no temporary files left in snapshots/")

    with h5py.File(os.path.join(wave, "surface_history.h5"), "r") as f:
        h_t = f["time"][:]
        h_depth = f["receivers/depth"][:]
        h_pos = f["receivers/position"][:]
        h_vel = f["velocity"][:]
    deep = np.flatnonzero(np.isclose(h_depth, h_depth.max()))

    r = simple.PVDReader(FileName=pvd)
    r.UpdatePipelineInformation()
    tv = np.array(r.TimestepValues, float).reshape(-1)
    check(len(tv) == len(times) and np.allclose(tv, times, rtol=0, atol=1e-6 * max(1.0, t_end)),
          f"ParaView's PVD reader: {len(tv)} time steps, snapshots.pvd lists {len(times)}")
    probed = {}
    for k, (t, pvtu) in enumerate(listed):
        points, cells, pieces = piece_sizes(folder, pvtu)
        present = [p for p in pieces if os.path.exists(os.path.join(folder, p))]
        if not check(len(pieces) == ranks and present == pieces,
                     f"{pvtu}: {len(present)} of its {len(pieces)} pieces present, one per rank ({ranks})"):
            continue
        r.UpdatePipeline(t)
        ds = dataset_of(servermanager.Fetch(r))
        if not check(ds is not None and ds.GetNumberOfPoints() == points and ds.GetNumberOfCells() == cells,
                     f"t = {t:g} s: ParaView shows {0 if ds is None else ds.GetNumberOfPoints()} points and "
                     f"{0 if ds is None else ds.GetNumberOfCells()} cells, the pieces hold {points} and {cells}"):
            continue
        x = vtk_to_numpy(ds.GetPoints().GetData()).astype(float)
        u, v, vr = (array(ds, n) for n in ("displacement", "velocity", "radial_velocity"))
        if not check(u is not None and v is not None and vr is not None and u.shape == (points, 3)
                     and v.shape == (points, 3) and vr.shape == (points,),
                     f"t = {t:g} s: arrays displacement (3), velocity (3), radial_velocity (1) at every point"):
            continue
        rad = np.linalg.norm(x, axis=1)
        check(rad.max() <= radius * (1 + 1e-3), f"t = {t:g} s: every point within the body "
              f"(largest |x| = {rad.max():.6g} m, radius {radius:g} m)")
        xhat = x / np.where(rad > 0, rad, 1)[:, None]
        err = np.abs(vr - np.sum(v * xhat, axis=1)).max()
        vmax = np.abs(v).max()
        check(err <= 1e-5 * vmax + 1e-30, f"t = {t:g} s: radial_velocity = velocity . x/|x| "
              f"(largest difference {err:.3g} m/s, |v| up to {vmax:.3g} m/s)")
        if k == 0:
            check(t == 0 and np.abs(u).max() == 0 and vmax == 0, "t = 0: displacement and velocity zero")
            continue
        check(vmax > 0 and np.abs(u).max() > 0, f"t = {t:g} s: the field is not zero (|v| up to {vmax:.3g} m/s)")
        if t > h_t[-1] + 1e-9 * max(1.0, t):
            print(f"note t = {t:g} s: after the surface record's last sample ({h_t[-1]:g} s): not probed")
            continue
        got, valid = probe_at(r, h_pos[deep], t)
        if check(valid.all(), f"t = {t:g} s: the {len(deep)} receivers {h_depth.max():g} m deep lie "
                 f"inside the snapshot ({int(valid.sum())} found)"):
            probed[t] = got
    # ParaView's probe of each snapshot against the record at its own time,
    # and (that the comparison tells times apart) at the other snapshots' times
    for t, got in probed.items():
        rel = {s: np.linalg.norm(got - recorded(h_t, h_vel, deep, s)) / np.linalg.norm(recorded(h_t, h_vel, deep, s))
               for s in probed}
        others = min((e for s, e in rel.items() if s != t), default=np.inf)
        check(rel[t] <= a.tolerance and rel[t] <= 0.5 * others,
              f"t = {t:g} s: ParaView's probe at the {len(deep)} receivers {h_depth.max():g} m deep gives "
              f"surface_history.h5's velocity to {rel[t]:.3f} relative L2 (tolerance {a.tolerance:g}; "
              f"against the record at the other snapshots' times: {others:.3f}, which must be at least twice that; "
              f"|v| up to {np.abs(recorded(h_t, h_vel, deep, t)).max():.3g} m/s)")
    check(len(probed) >= 2, f"{len(probed)} snapshots compared with the surface record (at least 2)")
    print(f"{len(listed)} snapshots; {len(failures)} failure(s)")
    return 1 if failures else 0


def recorded(h_t, h_vel, which, t):
    """The receivers' velocity at time @p t from surface_history.h5's samples
    (linear between the two around it)."""
    j = int(np.searchsorted(h_t, t))
    for k in (j - 1, j):  # a sample at t (to round-off), either side
        if 0 <= k < len(h_t) and abs(h_t[k] - t) < 1e-9 * max(1.0, t):
            return h_vel[k][which]
    w = (t - h_t[j - 1]) / (h_t[j] - h_t[j - 1])
    return (1 - w) * h_vel[j - 1][which] + w * h_vel[j][which]


def probe_at(reader, positions, t):
    """velocity at @p positions of the reader's data at time @p t (VTK's
    vtkProbeFilter, what ParaView's probe filters run) and the mask of the
    positions found inside a cell."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkProbeFilter
    reader.UpdatePipeline(t)
    ds = dataset_of(servermanager.Fetch(reader))
    p = vtkPoints()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(positions, dtype=float), deep=1))
    cloud = vtkPolyData()
    cloud.SetPoints(p)
    f = vtkProbeFilter()
    f.SetInputData(cloud)
    f.SetSourceData(ds)
    f.Update()
    out = f.GetOutput()
    return (vtk_to_numpy(out.GetPointData().GetArray("velocity")).astype(float),
            vtk_to_numpy(out.GetPointData().GetArray(f.GetValidPointMaskArrayName())).astype(bool))


if __name__ == "__main__":
    sys.exit(main())
