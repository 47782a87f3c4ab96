//! Non-planar lattice: a tapered wing with 21.8° dihedral against AVL.
//!
//! Source (published): the AVL comparisons in the test suite of
//! VortexLattice.jl (byuflowlab/VortexLattice.jl, `test/runtests.jl`,
//! testsets "AVL - Run 1 - Wing with Uniform Spacing" and "AVL - Run 4 -
//! Wing with Dihedral"; AVL input `test/avl/nonplanarwing1.avl`, run deck
//! `test/avl/run4`). Provenance and the numbers are copied in
//! `tests/data/avl_dihedral_wing/README.md`.
//!
//! Wing: sections (x, y, z, chord) = (0, 0, 0, 2.2) and (0.4, 7.5, 3.0, 1.8)
//! (Run 1: z_tip = 0), incidence 2° on both, mirrored in y = 0, 12 uniform
//! spanwise horseshoes, 1 chordwise; S_ref = 30 (both halves), α = 1°.
//! AVL: CL = 0.24324 (planar, Run 1), 0.24787 (dihedral, Run 4).
//!
//! Our lattice with Δx = 2.2 has one chordwise element per strip: the same
//! discrete horseshoe geometry as AVL's (bound vortex at c/4, control point
//! at 3c/4, legs along x, image in y = 0). Two evaluations:
//! - **AVL-like**: AVL's normal (incidence as a rotation about the strip's
//!   spanwise axis projected on the y-z plane — VortexLattice.jl's
//!   `avl_normal_vector`), the exact free stream (cos α, 0, sin α), and the
//!   near-field Kutta–Joukowski force with the full local velocity
//!   ([`AeroModel::kutta_joukowski_forces`]), lift normal to V. This is
//!   AVL's model; tolerance 1e-3 in CL, the one VortexLattice.jl uses for
//!   its own horseshoe lattice against these runs.
//! - **Linear** (what the flutter model uses): ŵ = −(i + α n_z),
//!   F = ρU²Γ̂ b n. On the dihedral wing it misses the second-order force of
//!   the in-plane (streamwise) velocity the image half induces on the bound
//!   vortices (≈ 0.7 % of CL here, zero on a planar wing); asserted within
//!   1 % of AVL.

use fw_core::aero::{AeroModel, AeroReference, LatticeSpec};
use fw_core::geometry::{ComponentGeometry, Geometry, rotation_x};

/// AVL's normal (VortexLattice.jl `avl_normal_vector`): the camber line
/// rotated by the incidence about the strip's spanwise axis projected on the
/// y-z plane, crossed with the leading-edge line `ds`.
fn avl_normal(ds: [f64; 3], inc: f64) -> [f64; 3] {
    let (st, ct) = inc.sin_cos();
    let h = (ds[1] * ds[1] + ds[2] * ds[2]).sqrt();
    let shat = [0.0, -ds[2] / h, ds[1] / h];
    let c = [ct, -st * shat[1], -st * shat[2]];
    let n = [
        c[1] * ds[2] - c[2] * ds[1],
        c[2] * ds[0] - c[0] * ds[2],
        c[0] * ds[1] - c[1] * ds[0],
    ];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    [n[0] / l, n[1] / l, n[2] / l]
}

/// CL of the AVL wing with tip height `z_tip` (0 = planar): (linear lattice,
/// AVL-like near-field with the full local velocity).
fn avl_wing_cl(z_tip: f64, chordwise: usize, strips: usize) -> (f64, f64) {
    let (x_tip, y_tip) = (0.4, 7.5);
    let span = (y_tip * y_tip + z_tip * z_tip).sqrt();
    let fold = z_tip.atan2(y_tip);
    let g = Geometry {
        components: vec![ComponentGeometry {
            name: "wing".into(),
            index: 0,
            root_chord: 2.2,
            tip_chord: 1.8,
            span,
            le_sweep: (x_tip / span).atan(),
            fold_angle: fold,
            origin: [0.0; 3].into(),
            rotation: rotation_x(fold),
        }],
        hinges: vec![],
    };
    let spec = LatticeSpec {
        panel_length: 2.2 / chordwise as f64,
        wake_relaxation: 0.99,
        mirror: true,
        strips: vec![strips],
        wake_panels: vec![1],
    };
    // S_ref = 30 for both halves: 15 for the modelled one.
    let model = AeroModel::new(
        &g,
        &spec,
        AeroReference {
            area: Some(15.0),
            chord: Some(2.0),
        },
    )
    .unwrap();
    let (inc, alpha) = (2f64.to_radians(), 1f64.to_radians());
    // Linear lattice: ŵ = −(i + α n_z).
    let wash: Vec<f64> = model
        .lattice
        .wing
        .iter()
        .map(|e| -(inc + alpha * e.normal[2]))
        .collect();
    let gamma = model.steady_circulation(&wash).unwrap();
    let f = model.steady_forces(&gamma);
    let lift: f64 = f
        .iter()
        .zip(&model.lattice.wing)
        .map(|(f, e)| f * e.normal[2])
        .sum();
    let cl_linear = lift / model.reference_area;
    // AVL's model: exact normals and free stream, forces with the full
    // local velocity, lift normal to V in the x-z plane.
    let v = [alpha.cos(), 0.0, alpha.sin()];
    let n_avl = avl_normal([x_tip, y_tip, z_tip], inc);
    let wash: Vec<f64> = (0..model.lattice.n_wing())
        .map(|_| -(v[0] * n_avl[0] + v[1] * n_avl[1] + v[2] * n_avl[2]))
        .collect();
    // Influence projected on AVL's normal rather than the plate's.
    let gamma = solve_with_normal(&model, n_avl, &wash);
    let fkj = model.kutta_joukowski_forces(&gamma, v);
    let lift: f64 = fkj
        .iter()
        .map(|f| 2.0 * (-f[0] * alpha.sin() + f[2] * alpha.cos()))
        .sum();
    (cl_linear, lift / model.reference_area)
}

/// Solve the steady lattice with the influence projected on `n` at every
/// collocation point (AVL's tilted normal).
fn solve_with_normal(model: &AeroModel, n: [f64; 3], wash: &[f64]) -> Vec<f64> {
    use fw_core::aero::kernel::horseshoe_mirrored;
    let lat = &model.lattice;
    let m = lat.n_wing();
    let mut a = vec![vec![0.0; m]; m];
    for (i, ei) in lat.wing.iter().enumerate() {
        for (j, ej) in lat.wing.iter().enumerate() {
            let u = horseshoe_mirrored(ei.collocation, ej.vortex[0], ej.vortex[1], lat.mirror);
            a[i][j] = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
        }
    }
    gauss(a, wash.to_vec())
}

/// Dense Gaussian elimination with partial pivoting (small systems).
fn gauss(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        let (top, bottom) = a.split_at_mut(k + 1);
        let pivot = &top[k];
        for (off, row) in bottom.iter_mut().enumerate() {
            let f = row[k] / pivot[k];
            for (x, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
            b[k + 1 + off] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x
}

#[test]
fn planar_reference_wing_matches_avl_run1() {
    let (lin, nl) = avl_wing_cl(0.0, 1, 12);
    println!("planar: CL = {lin:.5} linear, {nl:.5} AVL-like (AVL 0.24324)");
    assert!((lin - 0.24324).abs() < 1e-3, "{lin}");
    assert!((nl - 0.24324).abs() < 1e-3, "{nl}");
}

#[test]
fn dihedral_wing_matches_avl_run4() {
    let (lin, nl) = avl_wing_cl(3.0, 1, 12);
    println!("dihedral: CL = {lin:.5} linear, {nl:.5} AVL-like (AVL 0.24787)");
    assert!((nl - 0.24787).abs() < 1e-3, "{nl}");
    // The linear lattice (what the flutter model uses) drops the
    // second-order force of the image's in-plane velocity: within 1 %.
    assert!(((lin - 0.24787) / 0.24787).abs() < 0.01, "{lin}");
    // The dihedral increment itself (+0.00463 in AVL).
    let d = nl - avl_wing_cl(0.0, 1, 12).1;
    println!("dihedral increment: {d:.5} (AVL 0.00463)");
    assert!((d - 0.00463).abs() < 1e-3, "{d}");
}
