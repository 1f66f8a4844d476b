"""cocoa-compare (issue 8): malformed summaries are rejected with messages
that name the file and the problem; a comparison of a summary with itself
gives zero log-ratios, and of a summary with a copy whose peaks are doubled
gives log10(2) in every bin."""
import os, re, subprocess, sys

exe = os.path.join(os.environ["COCOA_BIN"], "cocoa-compare")
good = "theta_deg,depth_m,peak_vr_m_s,peak_ar_m_s2,peak_ur_m,rise_time_s,azimuth_deg,arrival_time_s\n"
rows = [(t, d, 0.5 / (1 + t / 30), 10 / (1 + t / 20), 0.01 / (1 + t / 40), 0.01, az, 0.002 * t + 0.01)
        for t in range(0, 181, 5) for d in (0, 3.5, 7) for az in (0, 90)]
with open("good.csv", "w") as f:
    f.write(good + "".join(",".join(str(x) for x in r) + "\n" for r in rows))
with open("double.csv", "w") as f:
    f.write(good + "".join(",".join(str(x) for x in (r[0], r[1], 2 * r[2], 2 * r[3], 2 * r[4]) + r[5:]) + "\n"
                           for r in rows))
cases = {
    "missing.csv": (None, r"'missing.csv' does not exist"),
    "empty.csv": ("", r"'empty.csv' is empty"),
    "nocols.csv": ("theta_deg,depth_m\n10,0\n",
                   r"nocols.csv: no column\(s\) 'peak_vr_m_s', 'peak_ar_m_s2', 'peak_ur_m', 'rise_time_s' "
                   r"\(the header has theta_deg, depth_m\) \(is it a surface summary\? doc/exchange.md\)"),
    "truncated.csv": (good + "10,0,0.1,1,0.01\n", r"truncated.csv, line 2: 5 fields, the header has 8"),
    "text.csv": (good + "10,0,fast,1,0.01,0.1,0,0.1\n", r"text.csv, line 2: column 'peak_vr_m_s' = 'fast' is not a number"),
    "theta.csv": (good + "190,0,0.1,1,0.01,0.1,0,0.1\n", r"line 2 of 'theta.csv': theta_deg = 190.0 is outside \[0, 180\]"),
    "header_only.csv": (good, r"has a header but no receivers"),
    "arrival.csv": (good + "10,0,0.1,1,0.01,0.1,0,late\n",
                    r"'arrival.csv': 'late' in column arrival_time_s is not a number"),
    "history_csv.csv": ("time,velocity\n0,1\n", r"history_csv.csv: no column\(s\) 'theta_deg',"),
}
failed = False
for name, (text, pattern) in cases.items():
    if text is not None:
        open(name, "w").write(text)
    r = subprocess.run([sys.executable, exe, "good.csv", name, "--out", "cmp_bad", "--no-plot"],
                       capture_output=True, text=True)
    msg = (r.stdout + r.stderr).strip()
    ok = r.returncode != 0 and re.search(pattern, msg)
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {msg}")
    failed |= not ok
r = subprocess.run([sys.executable, exe, "good.csv", "good.csv", "--out", "cmp_same"], capture_output=True, text=True)
print(r.stdout)
import json
same = json.load(open("cmp_same/compare.json"))
assert r.returncode == 0 and same["rms_log10_ratio_peak_vr_m_s"] == 0.0, "self-comparison is not zero"
r = subprocess.run([sys.executable, exe, "good.csv", "double.csv", "--out", "cmp_double", "--no-plot"],
                   capture_output=True, text=True)
dbl = json.load(open("cmp_double/compare.json"))
import math
for m in ("peak_vr_m_s", "peak_ar_m_s2", "peak_ur_m"):
    assert abs(dbl[f"mean_log10_ratio_{m}"] - math.log10(2)) < 1e-12, m
    assert abs(dbl[f"rms_log10_ratio_{m}"] - math.log10(2)) < 1e-12, m
assert dbl["rms_log10_ratio_arrival_time_s"] < 1e-12
assert dbl["n_bins"] == 19, dbl["n_bins"]
if failed:
    sys.exit("FAIL: a malformed file was not rejected with its message")
print("ok: reader and log-ratios verified")

# Issue 17: run folders with surface_history.h5 are compared over the window
# common to both records; a peak after the shorter record's end is not seen;
# a record with missing receivers or of another body is refused, naming it.
import h5py
import numpy as np


def history(folder, t_end, radius, peak_at, n_receivers=12, drop=0):
    os.makedirs(folder, exist_ok=True)
    t = np.arange(0, t_end + 1e-9, 0.01)
    th = np.linspace(0, 180, n_receivers)
    pos = radius * np.stack([np.cos(np.radians(th)), np.sin(np.radians(th)), 0 * th], axis=1)
    vr = np.zeros((len(t), n_receivers))
    vr[np.argmin(np.abs(t - 0.5)), :] = 1e-3          # a pulse inside both windows
    vr[np.argmin(np.abs(t - peak_at)), :] = 1.0       # and one that may lie outside
    v = vr[:, :, None] * pos[None] / radius
    with h5py.File(os.path.join(folder, "surface_history.h5"), "w") as f:
        f["time"] = t
        f["receivers/position"] = pos
        f["receivers/theta_deg"] = th
        f["receivers/depth"] = np.zeros(n_receivers)
        for name, x in (("velocity", v), ("acceleration", v), ("displacement", v)):
            f[name] = x[:, : n_receivers - drop]
        for name in ("velocity", "acceleration", "displacement"):
            f[f"radial/{name}"] = vr[:, : n_receivers - drop]


history("h_long", 3.0, 84.0, 2.5)
history("h_short", 2.0, 84.0, 1.9)
r = subprocess.run([sys.executable, exe, "h_long", "h_short", "--out", "cmp_window", "--no-plot"],
                   capture_output=True, text=True)
print(r.stdout, r.stderr)
w = json.load(open("cmp_window/compare.json"))
assert r.returncode == 0 and abs(w["window_s"][1] - 2.0) < 1e-9, w.get("window_s")
# In [0, 2 s] A's peak is the 1e-3 pulse, B's the 1.0 one: log10 ratio 3.
assert abs(w["mean_log10_ratio_peak_vr_m_s"] - 3.0) < 1e-9, w["mean_log10_ratio_peak_vr_m_s"]
r = subprocess.run([sys.executable, exe, "h_long", "h_short", "--out", "cmp_whole", "--no-plot",
                    "--window", "0.6"], capture_output=True, text=True)
w = json.load(open("cmp_whole/compare.json"))
assert r.returncode == 0 and abs(w["mean_log10_ratio_peak_vr_m_s"]) < 1e-9, "--window 0.6"
history("h_small_body", 2.0, 20.0, 1.0)
history("h_missing", 2.0, 84.0, 1.0, drop=3)
for folder, pattern in (("h_small_body", r"the bodies differ: 'h_long/surface_history.h5' .*'h_small_body/surface_history.h5'"),
                        ("h_missing", r"'h_missing/surface_history.h5': dataset '.*' has shape .*missing receivers")):
    r = subprocess.run([sys.executable, exe, "h_long", folder, "--out", "cmp_bad2", "--no-plot"],
                       capture_output=True, text=True)
    msg = (r.stdout + r.stderr).strip()
    good_msg = r.returncode != 0 and re.search(pattern, msg)
    print(f"{'ok  ' if good_msg else 'FAIL'} {folder}: {msg}")
    if not good_msg:
        sys.exit("FAIL: a mismatched history was not rejected with its message")
print("ok: common window, --window, mismatched body and missing receivers verified")

# compare.json is strict JSON (cocoapy.write_json) with its provenance: the
# comparison's options hashed, the files compared; a history lacking a
# dataset is refused naming the file and the dataset.
def strict(path):
    return json.load(open(path), parse_constant=lambda c: (_ for _ in ()).throw(ValueError(f"{path}: {c}")))


pv = strict("cmp_window/compare.json")["provenance"]
ok = (pv["written_by"] == "cocoa-compare" and re.fullmatch(r"[0-9a-f]{16}", pv["parameters_hash"])
      and pv["derived_from"] == [os.path.abspath(f"{d}/surface_history.h5") for d in ("h_long", "h_short")]
      and {"cocoa_version", "cocoa_revision", "created_utc"} <= set(pv))
print(f"{'ok  ' if ok else 'FAIL'} compare.json's provenance: {pv}")
if not ok:
    sys.exit("FAIL: compare.json lacks its provenance")
history("h_nodisp", 2.0, 84.0, 1.0)
with h5py.File("h_nodisp/surface_history.h5", "a") as f:
    del f["radial/displacement"]
r = subprocess.run([sys.executable, exe, "h_long", "h_nodisp", "--out", "cmp_bad3", "--no-plot"],
                   capture_output=True, text=True)
msg = (r.stdout + r.stderr).strip()
ok = r.returncode != 0 and re.search(r"h_nodisp/surface_history.h5: no dataset 'radial/displacement'", msg)
print(f"{'ok  ' if ok else 'FAIL'} h_nodisp: {msg}")
if not ok:
    sys.exit("FAIL: a history lacking a dataset was not refused with its name")
print("ok: compare.json's provenance, a missing dataset named")
