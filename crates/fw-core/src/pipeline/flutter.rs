//! Pipeline of the flutter sweep: case → component modes → system modes →
//! lattice → Eq. (20) → sweep. Only plain data flows between the stages.

use crate::aero::{AeroModel, DiscreteSystem, Lattice, ModalSamples};
use crate::aeroelastic::{
    self, AeroOperator, BalancedAero, Precomputed, Scheme, Solver, Structure, SweepResult,
    TrackParams, WakeLayout, WakeStrip, wake_elimination::ExactAero,
};
use crate::case::Case;
use crate::coupling::SystemModes;
use crate::error::{Error, Result};
use crate::structure::PlateModes;

/// Sample modes given in the coordinates of the component modes at the
/// lattice points: mode r is `Σ_i T[off_c + i, r] φ_{c,i}` on component c
/// (T = Π for system modes, T = I for the component modes themselves);
/// w and ∂w/∂ζ at the collocation points, w at the vortex points, in each
/// component frame.
pub fn sample_modes(
    aero: &AeroModel,
    component_modes: &[PlateModes],
    offsets: &[usize],
    T: &faer::Mat<f64>,
) -> Result<ModalSamples> {
    let pts = aero.lattice.sample_points();
    let m = pts.component.len();
    let n_modes = T.ncols();
    let mut s = ModalSamples {
        w_colloc: vec![vec![0.0; m]; n_modes],
        dw_dzeta_colloc: vec![vec![0.0; m]; n_modes],
        w_vortex: vec![vec![0.0; m]; n_modes],
    };
    for (c, range) in pts.ranges.iter().enumerate() {
        let modes = &component_modes[c];
        let off = offsets[c];
        let at = |which: &[[f64; 2]]| {
            modes
                .evaluate_many(&which[range.clone()])
                .map_err(|e| match e {
                    Error::Input { reason, .. } => Error::Numerical {
                        what: format!("lattice point off component {c}'s plate: {reason}"),
                    },
                    other => other,
                })
        };
        let colloc = at(&pts.collocation)?;
        let vortex = at(&pts.vortex)?;
        for r in 0..n_modes {
            for (k, j) in range.clone().enumerate() {
                let (mut w, mut d, mut wv) = (0.0, 0.0, 0.0);
                for i in 0..modes.n_modes() {
                    let p = T[(off + i, r)];
                    if p == 0.0 {
                        continue;
                    }
                    w += p * colloc.w[i][k];
                    d += p * colloc.dw_dzeta[i][k];
                    wv += p * vortex.w[i][k];
                }
                s.w_colloc[r][j] = w;
                s.dw_dzeta_colloc[r][j] = d;
                s.w_vortex[r][j] = wv;
            }
        }
    }
    Ok(s)
}

/// The lattice operator of Eqs. (14), (18) in system modal coordinates.
pub fn aero_operator(d: &DiscreteSystem, lattice: &Lattice) -> AeroOperator {
    let strips = lattice
        .strips
        .iter()
        .map(|st| WakeStrip {
            wing: st.wing(),
            first_wake: st.first_wake,
            n_wake: st.n_wake,
        })
        .collect();
    AeroOperator {
        panel_length: d.dx,
        A: d.a.clone(),
        B: d.b.clone(),
        E_velocity: d.e_dot.clone(),
        E_slope: d.e_slope.clone(),
        F_next: &d.w_vortex * &d.p2,
        F_prev: &d.w_vortex * &d.p1,
        wake: Some(WakeLayout {
            n_wing: lattice.n_wing(),
            strips,
            relaxation: lattice.wake_relaxation,
        }),
    }
}

/// The aerodynamics of one geometry in the coordinates q of the component
/// modes (all N of them): built once per fold-angle set and lattice, reused
/// for every hinge stiffness, damping ratio or number of system modes.
pub struct AeroBasis {
    /// Offsets of each component's block in q.
    pub offsets: Vec<usize>,
    /// The full-order operator products in q.
    pub pre: Precomputed,
    /// The balanced reduced lattice and the Hessenberg check in q
    /// (`Solver::Reduced`), if built.
    pub rom: Option<BalancedAero>,
    /// The lattice with its wake eliminated in q (`Solver::Fast`), if built.
    pub exact: Option<ExactAero>,
}

/// Build the lattice of `case` and its operator in component-mode
/// coordinates; with `solver == Fast` also the lattice with its wake
/// eliminated, with `Reduced` the balanced reduced lattice.
pub fn aero_basis(
    case: &Case,
    component_modes: &[PlateModes],
    solver: Solver,
) -> Result<AeroBasis> {
    // faer's own threading changes the rounding with the thread count and
    // does not pay on 2 cores (deps.md): keep its kernels sequential; the
    // parallelism is rayon's, over speeds, values and the two Gramians.
    faer::set_global_parallelism(faer::Par::Seq);
    let mut offsets = vec![0];
    for m in component_modes {
        offsets.push(offsets.last().unwrap() + m.n_modes());
    }
    let n = *offsets.last().unwrap();
    let aero = AeroModel::from_case(case)?;
    let identity = faer::Mat::<f64>::identity(n, n);
    let samples = sample_modes(&aero, component_modes, &offsets, &identity)?;
    let disc = aero.discrete_system(&samples)?;
    let pre = Precomputed::new(&aero_operator(&disc, &aero.lattice))?;
    let rom = match solver {
        Solver::Reduced => Some(BalancedAero::new(&pre, aeroelastic::ROM_TOLERANCE)?),
        Solver::Fast | Solver::Full => None,
    };
    let exact = match solver {
        Solver::Fast => Some(ExactAero::new(&pre)?),
        Solver::Reduced | Solver::Full => None,
    };
    Ok(AeroBasis {
        offsets,
        pre,
        rom,
        exact,
    })
}

/// Everything a sweep needs for one configuration.
pub struct FlutterModel {
    /// The truncated structural model (Eq. 10).
    pub structure: Structure,
    /// The full-order lattice products in the R system modes.
    pub pre: Precomputed,
    /// The reduced lattice and its check in the R system modes.
    pub rom: Option<BalancedAero>,
    /// The lattice with its wake eliminated in the R system modes.
    pub exact: Option<ExactAero>,
}

/// The flutter model of a configuration from its system modes and the
/// aerodynamic basis of its geometry (cheap: projections only).
pub fn flutter_model(case: &Case, system: &SystemModes, basis: &AeroBasis) -> Result<FlutterModel> {
    let R = case.modes.system_modes;
    let modal = system.truncated(R, case.modes.damping_ratio)?;
    if system.offsets != basis.offsets {
        return Err(Error::input(
            "modes",
            "system modes and aerodynamic basis use different component modes",
        ));
    }
    let pre = basis.pre.project(&modal.Pi)?;
    let rom = basis
        .rom
        .as_ref()
        .map(|r| r.project(&modal.Pi))
        .transpose()?;
    let exact = basis
        .exact
        .as_ref()
        .map(|x| x.project(&modal.Pi))
        .transpose()?;
    Ok(FlutterModel {
        structure: Structure {
            omega: modal.omega,
            damping_ratio: case.modes.damping_ratio,
        },
        pre,
        rom,
        exact,
    })
}

/// The sweep of a case over `speeds` [m/s] with the chosen solver.
pub fn sweep(
    case: &Case,
    speeds: &[f64],
    solver: Solver,
    scheme: Scheme,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let basis = aero_basis(case, &comps, solver)?;
    let model = flutter_model(case, &system, &basis)?;
    sweep_model(&model, case.flow.density, speeds, scheme, progress)
}

/// The sweep of a built flutter model: exact fast path when it holds the
/// eliminated lattice, reduced when it holds a reduced lattice, full-order
/// otherwise.
pub fn sweep_model(
    model: &FlutterModel,
    density: f64,
    speeds: &[f64],
    scheme: Scheme,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepResult> {
    let params = TrackParams::default();
    let (pre, st) = (&model.pre, &model.structure);
    match (&model.exact, &model.rom) {
        (Some(x), _) => {
            aeroelastic::sweep_exact(pre, x, st, density, speeds, scheme, &params, progress)
        }
        (None, Some(rom)) => {
            aeroelastic::sweep_reduced(pre, rom, st, density, speeds, scheme, &params, progress)
        }
        (None, None) => {
            aeroelastic::sweep_full(pre, st, density, speeds, scheme, &params, progress)
        }
    }
}

/// Critical flutter (and divergence) against one parameter: the JSON of
/// `fw study` (design.md §3).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize, PartialEq)]
pub struct FlutterStudy {
    /// The varied key path (`B.hinge.stiffness`, `C.fold_angle`, …).
    pub parameter: String,
    /// Its values (case units: N m/rad, deg, …).
    pub values: Vec<f64>,
    /// The lowest instability per value (None: stable over the speeds).
    pub critical: Vec<Option<aeroelastic::Critical>>,
    /// The divergence per value.
    pub divergence: Vec<Option<aeroelastic::Divergence>>,
    /// Every flutter crossing per value (onsets and offsets, hump modes).
    pub flutter: Vec<Vec<aeroelastic::FlutterPoint>>,
}

/// What the lattice depends on: the plates (through the component modes),
/// fold angles, lattice settings and reference quantities. Two cases with
/// the same key share one [`AeroBasis`].
fn aero_key(case: &Case) -> String {
    let comps: Vec<String> = (0..case.components.len())
        .map(|i| {
            let c = &case.components[i];
            format!(
                "{:?}|{:?}|{:?}|{:?}",
                case.plate_spec(i),
                c.fold_angle_deg,
                c.strips,
                c.wake_panels
            )
        })
        .collect();
    format!(
        "{comps:?}|{:?}|{:?}|{}",
        case.lattice, case.reference, case.modes.component_modes
    )
}

/// The flutter study of `case` over `values` of `path`, each swept over the
/// case's speed grid (the paper's Figs. 9, 12, 13, 15). Parallel over the
/// values; the plates are recomputed only where a value changes them, the
/// lattice (and its reduction) only where a value changes the geometry —
/// a hinge-stiffness or damping study builds the aerodynamics once.
pub fn study_flutter(
    case: &Case,
    path: &str,
    values: &[f64],
    solver: Solver,
    scheme: Scheme,
) -> Result<FlutterStudy> {
    use rayon::prelude::*;
    if values.is_empty() {
        return Err(Error::input("--vary", "no parameter values"));
    }
    let cases: Vec<Case> = values
        .iter()
        .map(|&v| super::case_with_value(case, path, v))
        .collect::<Result<_>>()?;
    let base_modes = super::component_modes(case)?;
    // One aerodynamic basis per distinct geometry.
    let mut keys: Vec<String> = Vec::new();
    let mut group = Vec::with_capacity(cases.len());
    for c in &cases {
        let k = aero_key(c);
        let g = keys.iter().position(|x| *x == k).unwrap_or_else(|| {
            keys.push(k);
            keys.len() - 1
        });
        group.push(g);
    }
    let firsts: Vec<usize> = (0..keys.len())
        .map(|g| group.iter().position(|&x| x == g).unwrap())
        .collect();
    let bases: Vec<(Vec<PlateModes>, AeroBasis)> = firsts
        .par_iter()
        .map(|&i| {
            let (modes, _) = super::component_modes_reusing(case, &base_modes, &cases[i])?;
            let basis = aero_basis(&cases[i], &modes, solver)?;
            Ok((modes, basis))
        })
        .collect::<Result<_>>()?;
    let results: Vec<SweepResult> = cases
        .par_iter()
        .zip(&group)
        .map(|(c, &g)| {
            let (modes, basis) = &bases[g];
            let system = super::system_modes(c, modes)?;
            let model = flutter_model(c, &system, basis)?;
            sweep_model(&model, c.flow.density, &c.speeds(), scheme, &|_| {})
        })
        .collect::<Result<_>>()?;
    Ok(FlutterStudy {
        parameter: path.to_string(),
        values: values.to_vec(),
        critical: results.iter().map(|r| r.critical.clone()).collect(),
        divergence: results.iter().map(|r| r.divergence.clone()).collect(),
        flutter: results.into_iter().map(|r| r.flutter).collect(),
    })
}

/// The `fw aero` report of a case: the steady rigid-wing solution at
/// `alpha` [rad] and, for the R system modes, the generalized aerodynamic
/// forces at the reduced frequencies `ks` (k = ω c_ref / 2U).
pub fn aero_report(case: &Case, alpha: f64, ks: &[f64]) -> Result<crate::aero::AeroReport> {
    if !alpha.is_finite() {
        return Err(Error::input("--alpha", "must be finite"));
    }
    if let Some(k) = ks.iter().find(|k| !(k.is_finite() && **k >= 0.0)) {
        return Err(Error::input(
            "--reduced-frequency",
            format!("must be non-negative and finite, got {k}"),
        ));
    }
    let aero = AeroModel::from_case(case)?;
    if ks.is_empty() {
        return aero.report(alpha, None, ks);
    }
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let R = case.modes.system_modes.min(system.n_modes());
    let modal = system.truncated(R, case.modes.damping_ratio)?;
    let samples = sample_modes(&aero, &comps, &system.offsets, &modal.Pi)?;
    aero.report(alpha, Some(&samples), ks)
}

/// The Eq. (20) pencil of a case at one airspeed `speed` [m/s].
pub fn state_space(case: &Case, speed: f64, scheme: Scheme) -> Result<aeroelastic::Pencil> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(Error::input(
            "speed",
            format!("must be positive and finite, got {speed}"),
        ));
    }
    let comps = super::component_modes(case)?;
    let system = super::system_modes(case, &comps)?;
    let basis = aero_basis(case, &comps, Solver::Full)?;
    let model = flutter_model(case, &system, &basis)?;
    model
        .pre
        .pencil(&model.structure, speed, case.flow.density, scheme)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Probe (not run by default): the duke sweep on the fast and full paths.
    #[test]
    #[ignore]
    fn duke_sweep_probe() {
        let case = Case::duke();
        let t = std::time::Instant::now();
        let speeds: Vec<f64> = case.speeds();
        let comps = crate::pipeline::component_modes(&case).unwrap();
        let system = crate::pipeline::system_modes(&case, &comps).unwrap();
        let basis = aero_basis(&case, &comps, Solver::Fast).unwrap();
        eprintln!(
            "basis {:?}, aero order {}",
            t.elapsed(),
            basis.exact.as_ref().unwrap().order()
        );
        let model = flutter_model(&case, &system, &basis).unwrap();
        let t = std::time::Instant::now();
        let fast = sweep_model(&model, 1.225, &speeds, Scheme::Exact, &|_| {}).unwrap();
        eprintln!(
            "fast {:?}: {:?} {:?} checks {}",
            t.elapsed(),
            fast.flutter,
            fast.divergence,
            fast.full_checks
        );
        let full_model = FlutterModel {
            rom: None,
            exact: None,
            ..model
        };
        let t = std::time::Instant::now();
        let full = sweep_model(&full_model, 1.225, &speeds, Scheme::Exact, &|_| {}).unwrap();
        eprintln!("full {:?}: {:?}", t.elapsed(), full.flutter);
        for (a, b) in fast.branches.iter().zip(&full.branches) {
            let d = a
                .damping
                .iter()
                .zip(&b.damping)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            eprintln!("branch {} max |Δg| {d:.2e}", a.mode);
        }
    }

    /// Probe (not run by default): time of the fast 141-speed duke sweep.
    #[test]
    #[ignore]
    fn duke_fast_timing_probe() {
        let case = Case::duke();
        let speeds: Vec<f64> = case.speeds();
        let comps = crate::pipeline::component_modes(&case).unwrap();
        let system = crate::pipeline::system_modes(&case, &comps).unwrap();
        let t = std::time::Instant::now();
        let basis = aero_basis(&case, &comps, Solver::Full).unwrap();
        eprintln!("lattice + Precomputed {:?}", t.elapsed());
        let t = std::time::Instant::now();
        let _ = aeroelastic::reduced::ReducedAero::new(&basis.pre, 1e-4, 2000).unwrap();
        eprintln!("balanced truncation {:?}", t.elapsed());
        let t = std::time::Instant::now();
        let _ = aeroelastic::hessenberg::HessenbergAero::new(&basis.pre).unwrap();
        eprintln!("hessenberg {:?}", t.elapsed());
        let t = std::time::Instant::now();
        let _ = ExactAero::new(&basis.pre).unwrap();
        eprintln!("wake elimination {:?}", t.elapsed());
        let t = std::time::Instant::now();
        let basis = aero_basis(&case, &comps, Solver::Fast).unwrap();
        eprintln!("basis {:?}", t.elapsed());
        let model = flutter_model(&case, &system, &basis).unwrap();
        for _ in 0..3 {
            let t = std::time::Instant::now();
            let fast = sweep_model(&model, 1.225, &speeds, Scheme::Exact, &|_| {}).unwrap();
            eprintln!(
                "fast {:?}: evals {} checks {} crit {:?}",
                t.elapsed(),
                fast.evaluations,
                fast.full_checks,
                fast.critical
            );
        }
    }

    /// The flutter model of `case` for `solver` (the probes' set-up).
    fn fast_model(case: &Case, solver: Solver) -> FlutterModel {
        let comps = crate::pipeline::component_modes(case).unwrap();
        let system = crate::pipeline::system_modes(case, &comps).unwrap();
        let basis = aero_basis(case, &comps, solver).unwrap();
        flutter_model(case, &system, &basis).unwrap()
    }

    /// Probe (not run by default): share of the eigensolver in one speed.
    #[test]
    #[ignore]
    fn duke_eigensolver_share_probe() {
        let model = fast_model(&Case::duke(), Solver::Reduced);
        let rom = model.rom.as_ref().unwrap();
        for (name, n) in [("full", 0), ("reduced", 1)] {
            let (mut tb, mut te) = (0.0, 0.0);
            for _ in 0..5 {
                let t = std::time::Instant::now();
                let S = if n == 0 {
                    model
                        .pre
                        .transition(&model.structure, 20.0, 1.225, Scheme::Exact)
                        .unwrap()
                } else {
                    rom.reduced
                        .transition(&model.structure, 20.0, 1.225, Scheme::Exact)
                        .unwrap()
                };
                tb += t.elapsed().as_secs_f64();
                let t = std::time::Instant::now();
                let _ = aeroelastic::eigenvalues(&S, "probe").unwrap();
                te += t.elapsed().as_secs_f64();
            }
            eprintln!(
                "{name}: build {:.2} ms, eigen {:.2} ms, eigen share {:.1} %",
                tb / 5e-3,
                te / 5e-3,
                100.0 * te / (tb + te)
            );
        }
    }

    /// Probe (not run by default): the fast sweep at θ_C = 85°, where the
    /// first branch is a real root among the wake's real lag roots.
    #[test]
    #[ignore]
    fn theta_c_85_probe() {
        let case = crate::pipeline::case_with_value(&Case::duke(), "C.fold_angle", 85.0).unwrap();
        let speeds: Vec<f64> = case.speeds();
        let model = fast_model(&case, Solver::Fast);
        let t = std::time::Instant::now();
        let fast = sweep_model(&model, 1.225, &speeds, Scheme::Exact, &|_| {}).unwrap();
        eprintln!(
            "fast {:?}: evals {} crit {:?}",
            t.elapsed(),
            fast.evaluations,
            fast.critical
        );
    }

    /// Probe (not run by default): numerical rank of the lattice powers
    /// M_a^(2^k) — the doubling Gramians' squarings become low-rank once the
    /// wake has convected (M^128: rank ≈ 150 at 1e-15), the basis of a
    /// cheaper Gramian tail (docs/performance.md).
    #[test]
    #[ignore]
    fn lattice_power_rank_probe() {
        let case = Case::duke();
        let comps = crate::pipeline::component_modes(&case).unwrap();
        let basis = aero_basis(&case, &comps, Solver::Full).unwrap();
        let mut A = basis.pre.Ma.clone();
        for k in 0..10 {
            let s = A.singular_values().unwrap();
            let s0 = s[0];
            let r = |t: f64| s.iter().filter(|&&v| v > t * s0).count();
            eprintln!(
                "M^{}: |A| {s0:.2e} rank(1e-8) {} rank(1e-12) {} rank(1e-15) {}",
                1usize << k,
                r(1e-8),
                r(1e-12),
                r(1e-15)
            );
            A = &A * &A;
        }
    }
}
