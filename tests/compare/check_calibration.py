"""Calibration (issue 8): a wave-stage run with known speeds (P 150 m/s,
S 90 m/s) is fed to the calibration as if it were DEM data; with a run at
the nominal speeds (100, 60 m/s) as the reference, the fit recovers both
known speeds within 5 %. The apparent speeds of the simple travel-time fits
are printed too: they are biased by several per cent (curved surface, finite
source), which is why the calibration is relative to the continuum model."""
import os, subprocess, sys

src, bin_dir = os.environ["COCOA_SOURCE"], os.environ["COCOA_BIN"]
sys.path.insert(0, f"{src}/tools")
import calibrate

mpirun = os.environ.get("COCOA_MPIEXEC", "mpirun")


def run(out, vp, vs):
    cmd = [mpirun, "-np", "2", f"{bin_dir}/cocoa-wave", f"{src}/prm/wave/dimorphos.prm", "--overwrite",
           "--set", f"Output directory={out}", "--set", f"Wave/Material/P speed={vp}",
           "--set", f"Wave/Material/S speed={vs}", "--set", "Wave/Mesh/Element size=10",
           "--set", "Wave/Time stepping/End time=3", "--set", "Wave/Output/Snapshot interval=0",
           "--set", "Wave/Receivers/Sample every=1", "--set", "Wave/Receivers/Cross-section times=",
           # travel-time fits of elastic waves (the nominal file is elastoplastic)
           "--set", "Wave/Material/Rheology=elastic", "--set", "Wave/Attenuation/Model=none",
           "--set", "Wave/Source/Model=prescribed traction"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout[-3000:], r.stderr[-3000:])
        sys.exit(f"FAIL: the wave run {out} failed")
    return calibrate.read_history(out)


known = run("calib_known", 150, 90)
nominal = run("calib_nominal", 100, 60)
app = calibrate.fit_speeds(known)
print(f"apparent (uncorrected) v_p = {app['p_speed_m_s']:.4g} m/s ({100 * (app['p_speed_m_s'] / 150 - 1):+.2f} %), "
      f"v_s = {app['s_speed_m_s']:.4g} m/s ({100 * (app['s_speed_m_s'] / 90 - 1):+.2f} %)")
fit = calibrate.fit_speeds_relative(known, nominal, 100.0, 60.0)
ep, es = fit["p_speed_m_s"] / 150 - 1, fit["s_speed_m_s"] / 90 - 1
print(f"calibrated v_p = {fit['p_speed_m_s']:.4g} m/s ({100 * ep:+.2f} %), v_s = {fit['s_speed_m_s']:.4g} m/s "
      f"({100 * es:+.2f} %), Rayleigh {fit['rayleigh_speed_m_s']:.4g} m/s")
assert abs(ep) < 0.05 and abs(es) < 0.05, "the calibration does not recover the known speeds within 5 %"
print("ok: calibration recovers known speeds")

# calibrate's own comparisons (before/after, written into its results) run
# cocoa-compare as a module: they work, and give what the command gives
# (loaded with exec() and no __file__ they stopped in a NameError).
import json  # noqa: E402

vp0, vs0 = calibrate.nominal_speeds("calib_nominal/wave.parameters.prm")
assert (vp0, vs0) == (100.0, 60.0), (vp0, vs0)
s = calibrate.load_cocoa_compare().compare("calib_known", "calib_nominal", "calib_compare_module", plot=False)
r = subprocess.run([sys.executable, f"{bin_dir}/cocoa-compare", "calib_known", "calib_nominal",
                    "--out", "calib_compare_cli", "--no-plot"], capture_output=True, text=True)
cli = json.load(open("calib_compare_cli/compare.json"))
s.pop("provenance"), cli.pop("provenance")
assert r.returncode == 0 and s == cli and s["n_bins"] > 0, (r.stderr, s, cli)
print(f"ok: calibrate's cocoa-compare (a module) equals the command ({s['n_bins']} bins; "
      f"RMS log10 peak v_r {s['rms_log10_ratio_peak_vr_m_s']:.4f}); nominal speeds {vp0:g}, {vs0:g} m/s")
