#!/usr/bin/python3
"""DEM ensembles over packing seeds (ctest coupling.ensemble, doc/dem.md
"Ensembles"), on a copy of the tiny pipeline's complete run (the
coupling.pipeline fixture):

- Coupling/DEM/Seeds per bin = 0 stops before any work (exit code 2, the
  entry named, no output folder made);
- 3 seeds per bin: the fixture's boxes are member 0 (up to date, skipped),
  members 1 and 2 run in their own folders; their packings and launches
  differ; each bin's lofted mass is the mean of its members' and the body's
  the mean of the members' totals (to round-off); summary.json states the
  spread of every DEM-derived number and the line-of-sight sampling error;
- a member whose folder is lost reruns alone (every other box is skipped)
  and the results come out the same, bit for bit;
- back to 1 seed per bin, the summary is the fixture's again (every box
  skipped)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pipeline_harness as ph  # noqa: E402
from cocoapy import read_csv, read_h5  # noqa: E402

N = 3


def values(path):
    with open(path) as f:
        j = json.load(f)
    j.pop("provenance", None)
    return j


def read_bytes(path):
    """An HDF5 file's datasets (type, shape, bytes; not its attributes, which
    hold the provenance and its time), any other file's bytes."""
    if path.endswith(".h5"):
        return ph.h5_bytes(path)
    with open(path, "rb") as f:
        return f.read()


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def main():
    ph.require_fixture()
    c = ph.Checks()
    fresh = os.path.abspath("output/ensemble_bad")
    ph.shutil.rmtree(fresh, ignore_errors=True)
    rc, log = ph.run(ph.command(fresh, ["--set", "Coupling/DEM/Seeds per bin=0"]))
    c.expect("0 seeds per bin: exit code 2", rc == 2, log)
    c.expect("0 seeds per bin: the message names the entry", "Seeds per bin" in log, log)
    c.expect("0 seeds per bin: no work done (no output folder)", not os.path.exists(fresh), log)

    out = ph.copy("ensemble", "run")
    args = ["--set", "Pipeline/Make figures=false"]
    rc, log = ph.run(ph.command(out, args, "--set", f"Coupling/DEM/Seeds per bin={N}"))
    c.expect(f"{N} seeds per bin: the run completes", rc == 0, log)
    bins = read_csv(os.path.join(out, "floor", "floor_bins.csv"))
    names = ["theta_%05.1f" % t for t, r in zip(bins["theta_deg"], bins["run_dem"]) if r]
    c.expect("member 0 is the fixture's box, up to date",
             all(f"cocoa: dem {n} is up to date, skipped" in log for n in names), log)
    c.expect("members 1 and 2 run in their own folders",
             all(f"cocoa: dem {n}_member{k} starts" in log for n in names for k in (1, 2)), log)
    dem = os.path.join(out, "dem")
    differ_packing = differ_launches = True
    for n in names:
        p = [read_h5(os.path.join(dem, n + s, "packing.h5"))[0]["position_m"]
             for s in ("", "_member1", "_member2")]
        differ_packing &= all(p[i].shape != p[j].shape or (p[i] != p[j]).any()
                              for i, j in ((0, 1), (0, 2), (1, 2)))
        launches = [read_h5(os.path.join(dem, n + s, "launches.h5"))[0]["velocity_m_s"]
                    for s in ("", "_member1")]
        if launches[0].size or launches[1].size:  # (a bin that launched nothing alike)
            differ_launches &= (launches[0].shape != launches[1].shape or
                                (launches[0] != launches[1]).any())
    c.expect("each bin's three packings differ", differ_packing)
    c.expect("members 0 and 1 of each bin that launched launch differently", differ_launches)

    e = values(os.path.join(out, "ejecta", "ejecta_summary.json"))
    members = e["member_lofted_mass_kg"]
    mean = sum(members) / N
    c.expect(f"the lofted mass {e['lofted_mass_kg']:.10g} kg is the members' mean {mean:.10g} "
             f"(members {', '.join('%.4g' % m for m in members)})",
             rel(e["lofted_mass_kg"], mean) < 1e-12 and len(members) == N)
    c.expect("the members' lofted masses differ", len(set(members)) == N)
    lof = read_csv(os.path.join(out, "ejecta", "lofting.csv"))
    mem = read_csv(os.path.join(out, "ejecta", "lofting_members.csv"))
    ok = True
    for t, m, ran in zip(lof["theta_deg"], lof["lofted_mass_kg"], lof["ran_dem"]):
        rows = mem["lofted_mass_kg"][mem["theta_deg"] == t]
        ok &= len(rows) == (N if ran else 0)
        # (the CSV's 10 significant digits)
        ok &= not ran or abs(m - rows.mean()) <= 1e-9 * max(abs(m), 1e-300)
    c.expect("each bin's lofted mass is its members' mean (lofting_members.csv)", ok)

    s = values(os.path.join(out, "report", "summary.json"))
    u = s.get("uncertainty", {})
    c.expect("summary.json: the spread over 3 seeds", u.get("n_seeds_per_bin") == N, str(s))
    keys = ["lofted_mass_kg", "fraction_above_escape", "optical_depth_layer",
            "optical_depth_line_of_sight_impacted", "peak_brightening_mag"]
    c.expect("summary.json: value, std and members of every DEM-derived number",
             all(k in u and u[k]["value"] == s[k] and len(u[k]["members"]) == N for k in keys)
             and u["lofted_mass_kg"]["std"] > 0, json.dumps(u)[:3000])
    c.expect("summary.json: the line-of-sight sampling error",
             (u.get("optical_depth_line_of_sight_impacted_sampling_error") or 0) > 0, str(u))
    c.expect("the printed summary shows value +- spread (3 seeds)",
             "+- " in log and f"({N} seeds)" in log, log[-3000:])

    lost = names[0] + "_member2"
    before = {n: read_bytes(os.path.join(out, n)) for n in
              ("ejecta/ejecta.h5", "ejecta/lofting_members.csv", "photometry/lightcurve.csv",
               f"dem/{lost}/launches.h5", f"dem/{lost}/packing.h5")}
    ph.shutil.rmtree(os.path.join(dem, lost))
    rc, log = ph.run(ph.command(out, args, "--set", f"Coupling/DEM/Seeds per bin={N}",
                                "--from", "dem"))
    c.expect("resume: the run completes", rc == 0, log)
    skipped = [f"{n}{s}" for n in names for s in ("", "_member1", "_member2")]
    skipped.remove(lost)
    c.expect("resume: every finished member is skipped",
             all(f"cocoa: dem {b} is up to date, skipped" in log for b in skipped), log)
    c.expect("resume: the lost member runs again", f"cocoa: dem {lost} starts" in log, log)
    changed = [n for n, b in before.items() if read_bytes(os.path.join(out, n)) != b]
    c.expect("resume: the results are the same, bit for bit", not changed, "differ: " + ", ".join(changed))

    rc, log = ph.run(ph.command(out, args, "--set", "Coupling/DEM/Seeds per bin=1"))
    c.expect("1 seed per bin: every box is skipped",
             rc == 0 and all(f"cocoa: dem {n} is up to date, skipped" in log for n in names), log)
    ref = values(os.path.join(ph.FIXTURE, "report", "summary.json"))
    c.expect("1 seed per bin: the summary is the fixture's (no 'uncertainty')",
             values(os.path.join(out, "report", "summary.json")) == ref)
    c.finish(f"coupling.ensemble: {len(names)} bins x {N} seeds; lofted mass "
             f"{s['lofted_mass_kg']:.4g} +- {u['lofted_mass_kg']['std']:.2g} kg")


if __name__ == "__main__":
    main()
