#!/usr/bin/python3
"""Fit the lofted dust mass, the crater ejecta mass, a speed scale of the
lofted dust and the size law to the observations (data/observations), by
MCMC (emcee) over a precomputed grid, without rerunning the dispersion.

usage: tools/cocoa_invert.py GRID_DIR [--law fixed|single|broken] [--prior log|linear] [--profile]
                             [--lofted-range 3,9.5] [--crater-range 5,9.5]
                             [--walkers 32] [--steps 3000] [--seed 1] [--out DIR]
                             [--model-error-mag 0.1 --model-error-rate 0.01 --model-error-days 1]
       tools/cocoa_invert.py GRID_DIR --check [--check-masses 8,7]

GRID_DIR holds one folder per speed scale k, k_<k>/photometry/particle_flux.h5
(tools/make-inversion-grid writes them from a pipeline run), and
ejecta_summary.json and lofting.csv of that run.

The shortcut (doc/observations.md):
* sizes and masses: each macro-particle's optically thin flux in each
  aperture and epoch is reweighted, r_i = (new law's mass per log radius) /
  (the run's) at its radius, each population's masses renormalised to the
  sampled mass (lofted M_L, crater M_C): F_pop = M_pop sum F_i r_i / sum m_i r_i;
* speed: log F interpolated linearly in log k between the grid's runs;
* optically thin: the nucleus is not dimmed and the dust does not shadow
  itself; --check compares this with the full photometry of each grid run.
Observables, residuals and their definitions: tools/observations.py.
Likelihood: Gaussian, variance = observed uncertainty^2 + model error^2
(the model errors are priors of this analysis, stated in its output)."""
import argparse
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import observations as obs  # noqa: E402
from cocoapy import read_json, write_json  # noqa: E402


class SizeLaw:
    """dN/ds ~ s^q1 up to sb, s^q2 above (as src/dispersion/size_law.h)."""

    def __init__(self, q1, q2=None, sb=None):
        self.q1, self.q2, self.sb = q1, (q1 if q2 is None else q2), (1.0 if sb is None else sb)

    def mass_per_log(self, s):
        x = s / self.sb
        return np.where(s <= self.sb, x ** self.q1, x ** self.q2) * s ** 4


class Grid:
    """The particle fluxes of the grid's runs, one per speed scale."""

    def __init__(self, root, run_law):
        import h5py
        k, flux, self.runs = [], [], []
        for d in sorted(os.listdir(root)):
            p = os.path.join(root, d, "photometry", "particle_flux.h5")
            if not (d.startswith("k_") and os.path.exists(p)):
                continue
            with h5py.File(p, "r") as f:
                k.append(float(d[2:]))
                flux.append(f["flux"][:])            # [aperture, epoch, particle]
                mass, radius, population = f["mass_kg"][:], f["radius_m"][:], f["population"][:]
                self.nucleus = f["nucleus_flux"][:]
                self.days = f["days_after_impact"][:]
                self.apertures = f["aperture_arcsec"][:]
                self.msun = float(f.attrs["solar_magnitude"])
            if flux[-1].shape != flux[0].shape:
                sys.exit(f"cocoa_invert: {p} has fluxes of shape {flux[-1].shape}, the first run {flux[0].shape}")
            self.runs.append(os.path.join(root, d, "photometry"))
        if len(k) < 2:
            sys.exit(f"cocoa_invert: {root} holds fewer than two grid runs (k_<k>/photometry/particle_flux.h5)")
        order = np.argsort(k)
        self.runs = [self.runs[i] for i in order]
        self.set_arrays(np.array(k)[order], np.array(flux)[order], mass, radius, population, run_law)

    def set_arrays(self, k, flux, mass, radius, population, run_law):
        """The grid from arrays: speed scales k [nk], fluxes [nk, aperture,
        epoch, particle], each particle's mass, radius and population (0
        lofted, 1 crater), the runs' size law."""
        self.k, self.flux = np.asarray(k, float), np.asarray(flux, float)
        self.mass, self.radius, self.population = mass, radius, population
        self.logk = np.log(self.k)
        self.run_law = run_law
        self.old = run_law.mass_per_log(self.radius)
        self.pop = [self.population == 0, self.population == 1]
        self.sampled = [self.mass[p].sum() for p in self.pop]
        self.s_range = (self.radius.min(), self.radius.max())
        # contiguous per population: lofted [k, aperture, epoch, i], crater (k = 1 run) [aperture, epoch, i]
        self.flux_lofted = np.ascontiguousarray(self.flux[:, :, :, self.pop[0]])
        self.flux_crater = np.ascontiguousarray(self.flux[int(np.argmin(np.abs(self.logk)))][:, :, self.pop[1]])

    def dust_flux(self, M, log_k, law):
        """Thin dust flux [aperture, epoch] for masses M = (M_L, M_C), the
        lofted dust's speed scale exp(log_k) and the size law."""
        r = law.mass_per_log(self.radius) / self.old
        out = 0
        for j, (p, Mj) in enumerate(zip(self.pop, M)):
            if Mj <= 0 or not p.any():
                continue
            norm = Mj / np.dot(self.mass[p], r[p])
            if j == 0:  # the speed scale acts on the lofted dust only: its two neighbouring runs
                i, t = bracket(self.logk, log_k)
                w = r[p] * norm
                out = out + interp_pair(self.flux_lofted[i] @ w, self.flux_lofted[i + 1] @ w, t)
            else:  # crater ejecta: the k = 1 run's (the speed scale is the lofted dust's)
                out = out + self.flux_crater @ (r[p] * norm)
        return out

    def curves(self, F_dust):
        """{aperture: curve} as tools/observations.py reads them."""
        out = {}
        for a, ap in enumerate(self.apertures):
            Fd = np.maximum(F_dust[a], 1e-300)
            out[float(ap)] = {"days_after_impact": self.days,
                              "delta_mag": -2.5 * np.log10(1 + Fd / self.nucleus),
                              "mag_dust": self.msun - 2.5 * np.log10(Fd),
                              "mag_total": self.msun - 2.5 * np.log10(self.nucleus + Fd)}
        return out


def crossing(xs, prof, dchi2):
    """The x above the profile's minimum where it first exceeds the minimum
    by dchi2 (linear between grid points); NaN if it never does."""
    c0, i0 = prof.min(), int(np.argmin(prof))
    above = np.nonzero(prof[i0:] > c0 + dchi2)[0]
    if len(above) == 0:
        return math.nan
    j = i0 + int(above[0])
    return float(np.interp(c0 + dchi2, [prof[j - 1], prof[j]], [xs[j - 1], xs[j]])) if j > 0 else float(xs[0])


def bracket(logk, x):
    """Index i of the grid interval [logk[i], logk[i+1]] holding x (clamped
    to the grid) and the fraction t of the way along it."""
    x = min(max(x, logk[0]), logk[-1])
    i = min(max(int(np.searchsorted(logk, x)) - 1, 0), len(logk) - 2)
    return i, (x - logk[i]) / (logk[i + 1] - logk[i])


def interp_pair(a, b, t):
    """Log-linear interpolation between non-negative arrays a (t = 0) and b
    (t = 1); linear where either is zero (no dust of that population left in
    the aperture in one of the runs: its logarithm would drive the flux to
    zero over the whole interval)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    both = (a > 0) & (b > 0)
    log = np.exp((1 - t) * np.log(np.where(both, a, 1)) + t * np.log(np.where(both, b, 1)))
    return np.where(both, log, (1 - t) * a + t * b)


def interp_log(logk, values, x):
    """log-linear interpolation of positive values[k, ...] at log k = x (clamped)."""
    i, t = bracket(logk, x)
    return interp_pair(values[i], values[i + 1], t)


class Posterior:
    def __init__(self, grid, observations, args):
        self.g, self.o, self.a = grid, observations, args
        self.names = ["log10 M_lofted [kg]", "log10 M_crater [kg]", "log k"]
        self.lo = [args.lofted_range[0], args.crater_range[0], grid.logk[0]]
        self.hi = [args.lofted_range[1], args.crater_range[1], grid.logk[-1]]
        if args.law == "fixed":
            pass  # the grid runs' own law (--run-law)
        elif args.law == "single":
            self.names += ["q"]
            self.lo += [-4.5]
            self.hi += [-2.5]
        else:
            self.names += ["q below break", "q above break", "log10 break radius [m]"]
            lsb = np.log10(grid.s_range)
            self.lo += [-3.5, -4.5, lsb[0] + 0.3]
            self.hi += [-1.5, -2.5, lsb[1] - 0.3]
        self.lo, self.hi = np.array(self.lo), np.array(self.hi)
        self.err = {"peak_brightening": args.model_error_mag, "fading_rate": args.model_error_rate,
                    "return_time": args.model_error_days}

    def law(self, th):
        if self.a.law == "fixed":
            return self.g.run_law
        if self.a.law == "single":
            return SizeLaw(th[3])
        return SizeLaw(th[3], th[4], 10 ** th[5])

    def predict(self, th):
        F = self.g.dust_flux((10 ** th[0], 10 ** th[1]), th[2], self.law(th))
        return obs.residuals(self.o, self.g.curves(F))

    def log_prior(self, th):
        if np.any(th < self.lo) or np.any(th > self.hi):
            return -np.inf
        if self.a.prior == "linear":  # uniform in the masses, not their logarithms
            return math.log(10) * (th[0] + th[1])
        return 0.0

    def __call__(self, th):
        lp = self.log_prior(th)
        if not np.isfinite(lp):
            return -np.inf
        return lp - 0.5 * self.chi2(th)

    def chi2(self, th):
        """Sum of the squared residuals over their variances (observed and model errors)."""
        chi2 = 0
        for r in self.predict(th):
            sig2 = r["uncertainty"] ** 2 + self.err[r["quantity"]] ** 2
            res = r["residual"]
            if not math.isfinite(res):
                # no model value (never back, no fading): a 5-sigma miss
                res = 5 * math.sqrt(sig2)
            chi2 += res * res / sig2
        return chi2

    def profile_bound(self, chain, dchi2=2.71, n=24):
        """The profile likelihood's one-sided 95 % upper bound on log10 M_L:
        at each of @p n fixed values of log10 M_L, the smallest chi2 over the
        other parameters (Nelder-Mead from the best chain sample nearest in
        log10 M_L and from the overall best); the bound is where the minimum
        exceeds the overall minimum by @p dchi2 (2.71: 95 % one-sided for one
        parameter). Independent of the priors on the masses (not of their
        ranges on the other parameters)."""
        from scipy.optimize import minimize
        best = chain[np.argmin([self.chi2(t) for t in chain[:: max(1, len(chain) // 2000)]]) * max(1, len(chain) // 2000)]
        xs = np.linspace(self.lo[0], self.hi[0], n)
        prof = []
        for x in xs:
            near = chain[np.argmin(np.abs(chain[:, 0] - x))]
            vals = []
            for start in (near, best):
                def f(rest):
                    th = np.concatenate([[x], rest])
                    if np.any(th < self.lo) or np.any(th > self.hi):
                        return 1e30
                    return self.chi2(th)
                r = minimize(f, np.clip(start[1:], self.lo[1:], self.hi[1:]), method="Nelder-Mead",
                             options={"xatol": 1e-3, "fatol": 1e-3, "maxiter": 2000})
                vals.append(r.fun)
            prof.append(min(vals))
        prof = np.array(prof)
        return xs, prof, crossing(xs, prof, dchi2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("grid")
    ap.add_argument("--observations", default=os.path.join(HERE, "..", "data", "observations", "dart_2022.csv"))
    ap.add_argument("--law", choices=["fixed", "single", "broken"], default="single",
                    help="size law fitted: fixed (the runs' law, --run-law), single (one index), broken (two and a break)")
    ap.add_argument("--run-law", default="-3.5", help="the grid run's size law: 'q' or 'q1,q2,break_m'")
    ap.add_argument("--prior", choices=["log", "linear"], default="log")
    ap.add_argument("--lofted-range", default="3,9.5", help="prior range of log10 M_lofted [kg]: LO,HI")
    ap.add_argument("--crater-range", default="5,9.5", help="prior range of log10 M_crater [kg]: LO,HI")
    ap.add_argument("--profile", action="store_true", help="also the profile-likelihood bound on M_lofted (scipy)")
    ap.add_argument("--walkers", type=int, default=32)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--burn", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stuck-dlogp", type=float, default=10.0,
                    help="drop a walker whose median log posterior after the burn-in lies more than this below the best "
                         "walker's (stuck in a poorer local mode, which the ensemble's moves cannot leave)")
    ap.add_argument("--model-error-mag", type=float, default=0.1, help="model error of a brightening [mag]")
    ap.add_argument("--model-error-rate", type=float, default=0.01, help="model error of a fading rate [mag/d]")
    ap.add_argument("--model-error-days", type=float, default=1.0, help="model error of the return time [d]")
    ap.add_argument("--check", action="store_true", help="compare the shortcut with each grid run's full photometry, then stop")
    ap.add_argument("--check-masses", help="with --check: the masses log10 M_lofted,log10 M_crater [kg] at which the "
                    "interpolation's error on the observables is measured (default: the runs' own)")
    ap.add_argument("--out", help="write posterior.json and posterior.png here")
    a = ap.parse_args()
    for name in ("lofted_range", "crater_range"):
        try:
            lo, hi = (float(x) for x in getattr(a, name).split(","))
        except ValueError:
            ap.error(f"--{name.replace('_', '-')} = '{getattr(a, name)}': expected LO,HI (log10 kg)")
        if not lo < hi:
            ap.error(f"--{name.replace('_', '-')} = '{getattr(a, name)}': LO must be below HI")
        setattr(a, name, (lo, hi))
    rl = [float(x) for x in a.run_law.split(",")]
    run_law = SizeLaw(*rl[:1]) if len(rl) == 1 else SizeLaw(rl[0], rl[1], rl[2])
    g = Grid(a.grid, run_law)
    o = obs.read_observations(a.observations)
    if a.check:
        masses = None
        if a.check_masses:
            try:
                masses = tuple(10 ** float(x) for x in a.check_masses.split(","))
            except ValueError:
                masses = ()
            if len(masses) != 2:
                ap.error(f"--check-masses = '{a.check_masses}': expected LOFTED,CRATER (log10 kg)")
        return check(g, run_law, o, masses)
    post = Posterior(g, o, a)
    import emcee
    rng = np.random.default_rng(a.seed)
    ndim = len(post.lo)
    p0 = post.lo + (post.hi - post.lo) * rng.uniform(0.2, 0.8, size=(a.walkers, ndim))
    np.random.seed(a.seed)  # emcee draws its moves from numpy's global generator
    sampler = emcee.EnsembleSampler(a.walkers, ndim, post)
    sampler.run_mcmc(p0, a.steps, progress=False)
    walkers_lnp = sampler.get_log_prob(discard=a.burn)  # [step, walker]
    stuck = stuck_walkers(walkers_lnp, a.stuck_dlogp)
    chain = sampler.get_chain(discard=a.burn)[:, ~stuck, :].reshape(-1, ndim)
    lnp = walkers_lnp[:, ~stuck].reshape(-1)
    best = chain[np.argmax(lnp)]
    try:
        tau = sampler.get_autocorr_time(discard=a.burn, quiet=True)
    except Exception:
        tau = np.full(ndim, np.nan)
    q = lambda x, p: float(np.percentile(x, p))  # noqa: E731
    M95 = 10 ** q(chain[:, 0], 95)
    # The regolith layer over the run's shaken area that lofts M95 (at the
    # run's lofted fraction and cohesion): the run's thickness x M95 / its lofted mass.
    grid_summary = os.path.join(a.grid, "ejecta_summary.json")
    s = read_json(grid_summary)
    h95 = float(s["layer_thickness_m"]) * M95 / float(s["lofted_mass_kg"])
    out = {"prior": a.prior, "law": a.law, "walkers": a.walkers, "steps": a.steps, "burn": a.burn, "seed": a.seed,
           "model_errors": post.err, "acceptance": float(np.mean(sampler.acceptance_fraction)),
           "stuck_walkers_dropped": int(stuck.sum()), "stuck_dlogp": a.stuck_dlogp,
           "autocorrelation_steps": [float(x) for x in tau],
           "parameters": {n: {"p2.5": q(chain[:, i], 2.5), "p50": q(chain[:, i], 50), "p97.5": q(chain[:, i], 97.5),
                              "p95": q(chain[:, i], 95), "best": float(best[i]), "prior": [float(post.lo[i]), float(post.hi[i])]}
                          for i, n in enumerate(post.names)},
           "lofted_mass_95_kg": M95,
           "layer_thickness_95_m": h95,
           "layer_thickness_note": "the run's regolith layer times M_95 / the run's lofted mass (same shaken area, lofted fraction and cohesion)",
           "best_fit_residuals": post.predict(best)}
    print(f"posterior ({a.law} size law, {a.prior} prior on the masses, {a.walkers} walkers x {a.steps} steps, burn {a.burn}; "
          f"acceptance {out['acceptance']:.2f}; autocorrelation {', '.join(f'{x:.0f}' for x in tau)} steps; {out['stuck_walkers_dropped']} of {a.walkers} walkers dropped as stuck, median log posterior more than {a.stuck_dlogp:g} below the best):")
    for n, v in out["parameters"].items():
        print(f"  {n:28s} median {v['p50']:.3g}  95 % interval {v['p2.5']:.3g} .. {v['p97.5']:.3g}  best {v['best']:.3g}")
    chi2 = post.chi2(best)
    out["best_fit_chi2"] = chi2
    out["n_observations"] = len(o)
    if a.profile:
        xs, prof, bound = post.profile_bound(chain)
        # The model does not fit (chi2 >> dof): the same bound with every variance scaled by
        # chi2_min / dof (Birge ratio), i.e. errors inflated until the best fit is acceptable.
        dof = max(len(o) - len(post.lo), 1)
        birge = max(float(prof.min()) / dof, 1.0)
        inflated = crossing(xs, prof, 2.71 * birge)
        out["profile"] = {"log10_M_lofted": [float(x) for x in xs], "min_chi2": [float(x) for x in prof],
                          "bound_95_log10_kg": bound, "dof": dof, "birge_ratio_squared": birge,
                          "bound_95_inflated_log10_kg": inflated,
                          "note": "one-sided 95 %: min chi2 over the other parameters exceeds the overall minimum by 2.71 "
                                  "(inflated: by 2.71 chi2_min/dof)"}
        fmt = lambda b: f"{10 ** b:.3g} kg" if math.isfinite(b) else "none inside the prior range"  # noqa: E731
        print(f"profile likelihood: 95 % upper bound on the lofted mass {fmt(bound)}; with the variances scaled by "
              f"chi2_min/dof = {birge:.3g} ({dof} dof): {fmt(inflated)}")
    print(f"best fit: chi2 {chi2:.1f} for {len(o)} observations")
    print(f"largest lofted dust mass at 95 %: {M95:.3g} kg; regolith layer over the run's shaken area: {h95:.3g} m "
          f"(the run's layer {s['layer_thickness_m']} m lofted {float(s['lofted_mass_kg']):.3g} kg)")
    print("best fit:\n" + obs.format_table(out["best_fit_residuals"]))
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        write_json(os.path.join(a.out, "posterior.json"), out, like=grid_summary)
        np.save(os.path.join(a.out, "chain.npy"), chain)
        plot(chain, post.names, os.path.join(a.out, "posterior.png"))
        import cocoa_report
        cocoa_report.observed_over_curves(g.curves(g.dust_flux((10 ** best[0], 10 ** best[1]), best[2], post.law(best))), o,
                                          os.path.join(a.out, "fitted_lightcurves.png"),
                                          f"best fit of the inversion ({a.law} law, {a.prior} prior; thin shortcut)")
    return 0


def stuck_walkers(lnp, dlogp):
    """Walkers (columns of lnp [step, walker], the log posterior after the
    burn-in) whose median lies more than dlogp below the best walker's
    median: stuck in a poorer local mode. Their samples are not the
    posterior's (their weight relative to the best is below exp(-dlogp))."""
    med = np.median(lnp, axis=0)
    return med < med.max() - dlogp


def check(g, run_law, observations=None, masses=None):
    """The shortcut's error: each grid run's thin, reweighted light curve
    (its own masses and law) against its full photometry (slab cells,
    nucleus dimmed), per aperture: the largest difference of the brightening."""
    M = (g.sampled[0], g.sampled[1])
    worst, worst_thin = 0, {}
    for j, (k, run) in enumerate(zip(g.k, g.runs)):
        F = g.dust_flux(M, math.log(k), run_law)
        model = g.curves(F)
        full = obs.read_curves(os.path.join(run, "lightcurve_apertures.csv"))
        if observations is not None:
            parts = []
            for t_, f_ in zip(obs.residuals(observations, model), obs.residuals(observations, full)):
                d = t_["model"] - f_["model"]
                parts.append(f"{t_['id']} {d:+.3g}" if math.isfinite(d) else f"{t_['id']} - ({t_['model']:.3g} / {f_['model']:.3g})")
                if math.isfinite(d):
                    worst_thin[t_["id"]] = max(worst_thin.get(t_["id"], 0), abs(d))
            print(f"k = {k:g}: observables, thin shortcut - full photometry: " + ", ".join(parts))
        for ap, c in model.items():
            f = obs.find_curve(full, ap)
            d = np.abs(c["delta_mag"] - f["delta_mag"])
            i = int(np.argmax(d))
            worst = max(worst, d[i])
            print(f"k = {k:g}, {ap:g}\": thin shortcut - full photometry: largest |d delta_mag| {d[i]:.3f} mag at +{c['days_after_impact'][i]:.3g} d; "
                  f"after 1 d {np.max(d[c['days_after_impact'] >= 1]):.3f} mag")
    # interpolation in k: leave each inner run out and predict it from its neighbours
    worst_obs = {}
    for j in range(1, len(g.k) - 1):
        keep = [i for i in range(len(g.k)) if i != j]
        pred = interp_log(g.logk[keep], np.einsum("kaei->kae", g.flux[keep][:, :, :, g.pop[0]]), g.logk[j])
        true = np.einsum("aei->ae", g.flux[j][:, :, g.pop[0]])
        late = g.days >= 1
        both = (pred[:, late] > 0) & (true[:, late] > 0)
        dm = 2.5 * np.abs(np.log10(pred[:, late][both] / true[:, late][both])) if both.any() else np.zeros(1)
        # where the run or its prediction has no lofted dust in the aperture, the flux
        # the other gives, as a fraction of the crater ejecta's there
        crater_late = np.einsum("aei->ae", g.flux_crater)[:, late]
        odd = ~both & ((pred[:, late] > 0) | (true[:, late] > 0))
        frac = float(np.max(np.abs(pred[:, late] - true[:, late])[odd] / crater_late[odd])) if odd.any() else 0.0
        print(f"interpolation in k: the k = {g.k[j]:g} run predicted from its neighbours: lofted dust flux off by up to {dm.max():.2f} mag "
              f"(median {np.median(dm):.2f}) after 1 d where both have lofted dust in the aperture ({int(both.sum())} of {both.size} "
              f"aperture-epochs); {int(odd.sum())} where only one has, there off by at most {frac:.2g} of the crater ejecta's flux")
        if observations is not None:
            # the fitted quantities themselves, the run's masses and law: interpolated lofted flux vs the run's own
            # at the masses asked for (the fluxes scale with them: reweighting is exact for masses)
            fl, fc = (1.0, 1.0) if masses is None else (masses[0] / g.sampled[0], masses[1] / g.sampled[1])
            crater = fc * np.einsum("aei->ae", g.flux_crater)
            true_obs = obs.residuals(observations, g.curves(fl * true + crater))
            pred_obs = obs.residuals(observations, g.curves(fl * pred + crater))
            diffs = []
            for t_, p_ in zip(true_obs, pred_obs):
                d = p_["model"] - t_["model"]
                diffs.append(f"{t_['id']} {d:+.3g}" if math.isfinite(d) else f"{t_['id']} -")
                worst_obs[t_["id"]] = max(worst_obs.get(t_["id"], 0), abs(d) if math.isfinite(d) else math.inf)
            at = "the run's masses" if masses is None else f"M_L {masses[0]:.3g} kg, M_C {masses[1]:.3g} kg"
            print(f"    its observables, interpolated - own (lofted and crater at {at}): " + ", ".join(diffs))
    print(f"largest thin-shortcut error {worst:.3f} mag")
    print("largest thin-shortcut error of each observable: " + ", ".join(f"{k} {v:.3g}" for k, v in worst_thin.items()))
    if worst_obs:
        print("largest interpolation error of each observable (leaving a run out: twice the grid's spacing): " +
              ", ".join(f"{k} {v:.3g}" for k, v in worst_obs.items()))
    return 0


def plot(chain, names, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(names)
    fig, ax = plt.subplots(n, n, figsize=(2.4 * n, 2.4 * n))
    for i in range(n):
        for j in range(n):
            a = ax[i, j]
            if j > i:
                a.axis("off")
            elif i == j:
                a.hist(chain[:, i], bins=40, color="C0")
                if i == 0:
                    a.axvline(np.percentile(chain[:, 0], 95), color="k", ls="--", label="95 %")
                    a.legend(fontsize=7)
            else:
                a.hist2d(chain[:, j], chain[:, i], bins=40, cmap="Blues")
            if i == n - 1:
                a.set_xlabel(names[j], fontsize=8)
            if j == 0 and i > 0:
                a.set_ylabel(names[i], fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=100)


if __name__ == "__main__":
    sys.exit(main())
