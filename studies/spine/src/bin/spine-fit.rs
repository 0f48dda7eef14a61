//! A global search over the spine's calibration factors, scored by the study's own checks
//! (`bushkit_spine::targets`) rather than by the calibration crate's smooth residuals: the score
//! is the sum of squared normalized miss distances of the *fitted* checks (the distance outside
//! the band over the band's half-width; the mode margins and characters as a continuous margin
//! deficit plus a fixed cost for a wrong character) plus the log-prior of the calibration spec,
//! Σ ((ln p − ln p₀)/σ)². Held-out checks are printed, never scored.
//!
//! The search runs on one thread: Latin-hypercube starts in log space (around the start point
//! within `--radius`, or over the whole bounds with `--full`), then a coordinate (pattern)
//! search or Nelder–Mead from the best starts.
//!
//! ```text
//! cargo run --release -p bushkit-spine --bin spine-fit -- --time
//! cargo run --release -p bushkit-spine --bin spine-fit -- --starts 40 --radius 0.7 --budget 3000
//! cargo run --release -p bushkit-spine --bin spine-fit -- --starts 0 --set k_shear_lat_scale=0.5 --method nm
//! ```

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use bushkit_assembly::Assembly;
use bushkit_calibrate::CalibrationSpec;
use bushkit_spine::targets::{Check, MODE_MARGIN, Role, checks, identify_modes, render_checks};
use clap::Parser;

/// Search the spine's calibration factors against the study's fitted targets.
#[derive(Parser, Debug)]
#[command(version)]
struct Args {
    /// The assembly [default: assets/spine.assembly.ron].
    #[arg(long)]
    asset: Option<PathBuf>,
    /// The calibration spec (parameters, bounds, priors) [default: assets/spine/calibration.ron].
    #[arg(long)]
    spec: Option<PathBuf>,
    /// NAME=VALUE: start value of a parameter (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Keep a parameter at its start value (repeatable).
    #[arg(long = "fix", value_name = "NAME")]
    fix: Vec<String>,
    /// Time one evaluation (five repeats) and exit.
    #[arg(long)]
    time: bool,
    /// Score the start point, print its tables and exit.
    #[arg(long)]
    score: bool,
    /// Number of Latin-hypercube starts (0: local search from the start point only).
    #[arg(long, default_value_t = 20)]
    starts: usize,
    /// Half-width of the start box around the start point, in ln units.
    #[arg(long, default_value_t = 0.7)]
    radius: f64,
    /// Draw the starts over the whole bounds instead of around the start point.
    #[arg(long)]
    full: bool,
    /// Local searches from the best this many starts (the start point is always one of them).
    #[arg(long, default_value_t = 2)]
    locals: usize,
    /// Local method: `coord` (pattern search) or `nm` (Nelder–Mead).
    #[arg(long, default_value = "coord")]
    method: String,
    /// Evaluations per local search.
    #[arg(long, default_value_t = 1500)]
    budget: usize,
    /// Initial step of the local search, in ln units.
    #[arg(long, default_value_t = 0.3)]
    step: f64,
    /// Weight of the log-prior term.
    #[arg(long, default_value_t = 1.0)]
    prior_weight: f64,
    /// Seed of the start sampler.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write the best factors into this assembly file's `overrides` block (a copy of the asset).
    #[arg(long)]
    write: Option<PathBuf>,
}

/// Cost of a wrong mode character (in squared half-widths).
const CHARACTER_COST: f64 = 4.0;
/// Cost of a check that could not be measured (no such peak or mode).
const NAN_COST: f64 = 100.0;

struct Problem {
    base: Assembly,
    names: Vec<String>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Prior centre (ln) and σ (ln) per parameter; σ = ∞ without a prior.
    prior: Vec<(f64, f64)>,
    free: Vec<bool>,
    prior_weight: f64,
    evals: usize,
}

struct Scored {
    total: f64,
    targets: f64,
    prior: f64,
    checks: Vec<Check>,
}

impl Problem {
    fn assembly(&self, x: &[f64]) -> Result<Assembly> {
        let mut asm = self.base.clone();
        for (n, v) in self.names.iter().zip(x) {
            asm.set_parameter(n, v.exp())?;
        }
        Ok(asm)
    }

    fn evaluate(&mut self, x: &[f64]) -> Scored {
        self.evals += 1;
        let prior: f64 = x
            .iter()
            .zip(&self.prior)
            .map(|(v, (c, s))| ((v - c) / s).powi(2))
            .sum::<f64>()
            * self.prior_weight;
        let fail = |prior| Scored {
            total: f64::INFINITY,
            targets: f64::INFINITY,
            prior,
            checks: Vec::new(),
        };
        let Ok(asm) = self.assembly(x) else {
            return fail(prior);
        };
        let Ok(an) = bushkit_modal::analyze(asm.model(), false) else {
            return fail(prior);
        };
        let Ok((cs, _)) = checks(&an) else {
            return fail(prior);
        };
        let ids = identify_modes(&an);
        let mut targets = 0.0;
        for c in cs.iter().filter(|c| c.role == Role::Fitted) {
            targets += if let Some(k) = c.id.strip_prefix("margin_") {
                let i = ["0.27", "0.34", "0.39", "4.7", "6.8", "15.7"]
                    .iter()
                    .position(|p| *p == k)
                    .unwrap_or(0);
                match &ids[i] {
                    None => NAN_COST,
                    Some(m) => {
                        let deficit = if m.criterion > 0.0 {
                            ((MODE_MARGIN * m.runner_up / m.criterion).ln() / MODE_MARGIN.ln()).max(0.0)
                        } else {
                            10.0
                        };
                        deficit.powi(2) + if m.character_ok { 0.0 } else { CHARACTER_COST }
                    }
                }
            } else if c.measured.is_nan() {
                NAN_COST
            } else {
                let half = 0.5 * (c.hi - c.lo);
                (c.miss() / half).powi(2)
            };
        }
        Scored {
            total: targets + prior,
            targets,
            prior,
            checks: cs,
        }
    }

    fn clamp(&self, x: &mut [f64]) {
        for i in 0..x.len() {
            x[i] = x[i].clamp(self.lo[i], self.hi[i]);
        }
    }

    /// `x` with coordinate `i` moved by `d` and clamped to the bounds; `None` if the bound
    /// leaves it where it was.
    fn moved(&self, x: &[f64], i: usize, d: f64) -> Option<Vec<f64>> {
        let mut y = x.to_vec();
        y[i] += d;
        self.clamp(&mut y);
        (y[i] != x[i]).then_some(y)
    }
}

/// A small deterministic generator (splitmix64), so a run is reproducible from its seed.
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn summary(s: &Scored) -> String {
    let missed: Vec<String> = s
        .checks
        .iter()
        .filter(|c| c.role == Role::Fitted && !c.met())
        .map(|c| c.id.to_owned())
        .collect();
    format!(
        "score {:.3} (targets {:.3}, prior {:.3}); fitted missed: {}",
        s.total,
        s.targets,
        s.prior,
        if missed.is_empty() {
            "none".into()
        } else {
            missed.join(" ")
        }
    )
}

fn coordinate_search(p: &mut Problem, x0: &[f64], f0: f64, step0: f64, budget: usize) -> (Vec<f64>, f64) {
    let (mut x, mut f) = (x0.to_vec(), f0);
    let mut step = step0;
    let start = p.evals;
    let t = Instant::now();
    while step > 0.004 && p.evals - start < budget {
        let mut improved = false;
        for i in 0..x.len() {
            if !p.free[i] {
                continue;
            }
            for dir in [1.0, -1.0] {
                let Some(y) = p.moved(&x, i, dir * step) else {
                    continue;
                };
                let s = p.evaluate(&y);
                if s.total < f - 1e-9 {
                    // Try to keep going in the same direction (a doubled step).
                    let mut last = summary(&s);
                    let (mut xb, mut fb) = (y, s.total);
                    while let Some(z) = p.moved(&xb, i, dir * step) {
                        let sz = p.evaluate(&z);
                        if sz.total < fb - 1e-9 {
                            last = summary(&sz);
                            (xb, fb) = (z, sz.total);
                        } else {
                            break;
                        }
                    }
                    x = xb;
                    f = fb;
                    improved = true;
                    eprintln!(
                        "  [{:5} evals, {:6.1} s] {} {:+.3} → {:.4}: {last}",
                        p.evals - start,
                        t.elapsed().as_secs_f64(),
                        p.names[i],
                        dir * step,
                        x[i].exp()
                    );
                    break;
                }
            }
        }
        if !improved {
            step *= 0.5;
            eprintln!("  step → {step:.4} (score {f:.4})");
        }
    }
    (x, f)
}

fn nelder_mead(p: &mut Problem, x0: &[f64], f0: f64, step0: f64, budget: usize) -> (Vec<f64>, f64) {
    let free: Vec<usize> = (0..x0.len()).filter(|i| p.free[*i]).collect();
    let n = free.len();
    let start = p.evals;
    let t = Instant::now();
    let mut simplex: Vec<(Vec<f64>, f64)> = vec![(x0.to_vec(), f0)];
    for &i in &free {
        let mut y = x0.to_vec();
        y[i] += step0;
        p.clamp(&mut y);
        if y[i] == x0[i] {
            y[i] -= step0;
            p.clamp(&mut y);
        }
        let s = p.evaluate(&y).total;
        simplex.push((y, s));
    }
    let mut best = f0;
    while p.evals - start < budget {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if simplex[0].1 < best - 1e-9 {
            best = simplex[0].1;
            eprintln!(
                "  [{:5} evals, {:6.1} s] NM best {best:.4}",
                p.evals - start,
                t.elapsed().as_secs_f64()
            );
        }
        let spread = simplex[n].1 - simplex[0].1;
        if spread.abs() < 1e-6 {
            break;
        }
        let mut c = vec![0.0; x0.len()];
        for (v, _) in &simplex[..n] {
            for (ci, vi) in c.iter_mut().zip(v) {
                *ci += vi / n as f64;
            }
        }
        let worst = simplex[n].clone();
        let along = |a: f64| -> Vec<f64> {
            c.iter()
                .zip(&worst.0)
                .map(|(ci, wi)| ci + a * (ci - wi))
                .collect()
        };
        let mut xr = along(1.0);
        p.clamp(&mut xr);
        let fr = p.evaluate(&xr).total;
        if fr < simplex[0].1 {
            let mut xe = along(2.0);
            p.clamp(&mut xe);
            let fe = p.evaluate(&xe).total;
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let mut xc = along(if fr < worst.1 { 0.5 } else { -0.5 });
            p.clamp(&mut xc);
            let fc = p.evaluate(&xc).total;
            if fc < worst.1.min(fr) {
                simplex[n] = (xc, fc);
            } else {
                let b = simplex[0].0.clone();
                for k in 1..=n {
                    let mut y: Vec<f64> = b
                        .iter()
                        .zip(&simplex[k].0)
                        .map(|(bi, yi)| bi + 0.5 * (yi - bi))
                        .collect();
                    p.clamp(&mut y);
                    let fy = p.evaluate(&y).total;
                    simplex[k] = (y, fy);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex.swap_remove(0)
}

fn write_overrides(src: &str, names: &[String], x: &[f64]) -> Result<String> {
    let Some(open) = src.find("overrides: {") else {
        bail!("no `overrides: {{` block");
    };
    let body_start = open + "overrides: {".len();
    let Some(close_rel) = src[body_start..].find('}') else {
        bail!("unterminated overrides block");
    };
    let indent = "                ";
    let mut body = String::from("\n");
    for (n, v) in names.iter().zip(x) {
        body += &format!("{indent}\"{n}\": {:?},\n", v.exp());
    }
    body += "            ";
    Ok(format!(
        "{}{}{}",
        &src[..body_start],
        body,
        &src[body_start + close_rel..]
    ))
}

fn main() -> Result<()> {
    let args = Args::parse();
    let root = bushkit_spine::workspace_root();
    let path = args
        .asset
        .clone()
        .unwrap_or_else(|| root.join("assets/spine.assembly.ron"));
    let spec_path = args
        .spec
        .clone()
        .unwrap_or_else(|| root.join("assets/spine/calibration.ron"));
    let mut base = Assembly::from_file(&path).with_context(|| format!("loading {}", path.display()))?;
    let spec: CalibrationSpec = ron::from_str(
        &std::fs::read_to_string(&spec_path).with_context(|| format!("reading {}", spec_path.display()))?,
    )
    .with_context(|| format!("parsing {}", spec_path.display()))?;
    bushkit_spine::apply_sets(&mut base, &args.set)?;
    let mut x0 = Vec::new();
    let (mut names, mut lo, mut hi, mut prior, mut free) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for ps in &spec.parameters {
        let Some(v) = base.parameter(&ps.name) else {
            bail!("parameter {} is not in the assembly", ps.name);
        };
        if !(ps.lower > 0.0 && ps.upper > ps.lower) {
            bail!("parameter {}: bounds must satisfy 0 < lower < upper", ps.name);
        }
        names.push(ps.name.clone());
        lo.push(ps.lower.ln());
        hi.push(ps.upper.ln());
        x0.push(v.clamp(ps.lower, ps.upper).ln());
        let c = ps.prior_center.unwrap_or(v).ln();
        prior.push((c, ps.prior_sigma_ln.unwrap_or(f64::INFINITY)));
        free.push(!args.fix.contains(&ps.name));
    }
    for f in &args.fix {
        if !names.contains(f) {
            bail!("--fix {f}: not a parameter of the spec");
        }
    }
    let mut p = Problem {
        base,
        names,
        lo,
        hi,
        prior,
        free,
        prior_weight: args.prior_weight,
        evals: 0,
    };

    if args.time {
        let t = Instant::now();
        for _ in 0..5 {
            p.evaluate(&x0);
        }
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        println!(
            "one evaluation (analysis + checks): {:.3} s (mean of 5); load average {}",
            t.elapsed().as_secs_f64() / 5.0,
            load.trim()
        );
        return Ok(());
    }

    let s0 = p.evaluate(&x0);
    println!("start: {}", summary(&s0));
    if args.score {
        print!("{}", render_checks(&s0.checks));
        return Ok(());
    }

    // Latin-hypercube starts in log space.
    let t = Instant::now();
    let mut rng = Rng(args.seed);
    let n = x0.len();
    let perms: Vec<Vec<usize>> = (0..n)
        .map(|_| {
            let mut v: Vec<usize> = (0..args.starts).collect();
            for i in (1..v.len()).rev() {
                let j = (rng.next_f64() * (i + 1) as f64) as usize;
                v.swap(i, j.min(i));
            }
            v
        })
        .collect();
    let mut pool: Vec<(Vec<f64>, f64)> = vec![(x0.clone(), s0.total)];
    for k in 0..args.starts {
        let mut x = x0.clone();
        for i in 0..n {
            if !p.free[i] {
                continue;
            }
            let u = (perms[i][k] as f64 + rng.next_f64()) / args.starts as f64;
            let (a, b) = if args.full {
                (p.lo[i], p.hi[i])
            } else {
                (
                    (x0[i] - args.radius).max(p.lo[i]),
                    (x0[i] + args.radius).min(p.hi[i]),
                )
            };
            x[i] = a + u * (b - a);
        }
        let s = p.evaluate(&x);
        eprintln!(
            "start {:3}/{} [{:6.1} s]: {}",
            k + 1,
            args.starts,
            t.elapsed().as_secs_f64(),
            summary(&s)
        );
        pool.push((x, s.total));
    }
    pool.sort_by(|a, b| a.1.total_cmp(&b.1));
    if !pool.iter().take(args.locals).any(|(x, _)| *x == x0) {
        let i = pool.iter().position(|(x, _)| *x == x0).unwrap_or(0);
        let keep = pool.remove(i);
        pool.insert(args.locals.saturating_sub(1).min(pool.len()), keep);
    }
    let mut best: (Vec<f64>, f64) = (x0.clone(), s0.total);
    for (k, (x, f)) in pool.iter().take(args.locals.max(1)).enumerate() {
        eprintln!("local search {} from score {f:.4} ({})", k + 1, args.method);
        let r = match args.method.as_str() {
            "nm" => nelder_mead(&mut p, x, *f, args.step, args.budget),
            "coord" => coordinate_search(&mut p, x, *f, args.step, args.budget),
            m => bail!("--method {m}: expected coord or nm"),
        };
        eprintln!("local search {} ends at score {:.4}", k + 1, r.1);
        if r.1 < best.1 {
            best = r;
        }
    }
    let sb = p.evaluate(&best.0);
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "best after {} evaluations in {:.1} s (load average {}): {}",
        p.evals,
        t.elapsed().as_secs_f64(),
        load.trim(),
        summary(&sb)
    );
    print!("{}", render_checks(&sb.checks));
    println!("factors:");
    for (nm, v) in p.names.iter().zip(&best.0) {
        println!("  --set {nm}={:?}", v.exp());
    }
    if let Some(out) = args.write {
        let src = std::fs::read_to_string(&path)?;
        std::fs::write(&out, write_overrides(&src, &p.names, &best.0)?)
            .with_context(|| format!("writing {}", out.display()))?;
        println!("wrote {}", out.display());
    }
    Ok(())
}
