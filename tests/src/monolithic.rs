//! A monolithic finite-element reference of a *flat* hinged chain: the
//! converged answer the component mode synthesis must approach.
//!
//! All component plates are assembled into one block-diagonal sparse
//! pencil (`fw_core::structure::assemble`, the same DKQ/ACM elements as the
//! component bases), and each hinge is modelled directly in the assembled
//! matrices with the hinge model of `fw_core::coupling::interface` (the
//! same tie points and pad-averaged rotation quadrature):
//!
//! - every tie `ℓ_in(u) = ℓ_out(u)` (w at each tie point; for a 3-D point
//!   attachment also ∂w/∂ζ, the rotation about the global y axis of a flat
//!   chain) by a penalty `α (tᵀu)²`, with α = `penalty` · Σᵢ K_ii tᵢ² / |t|⁴
//!   (each tie as stiff, relative to the plate, whatever its units; checked
//!   in the tests by varying it: the penalty error is O(1/α));
//! - the spring `K_j (g_jᵀ u)²` on the (pad-averaged) relative rotation
//!   about the hinge axis, exactly as in Eq. (5).
//!
//! The chain is flat (every fold angle 0), so in-plane motion decouples and
//! the two kinematics differ only by the point-rotation ties. The pencil is
//! solved directly by the shift-invert Lanczos of `fw_core::structure::eigen`
//! — no modal truncation anywhere, so at a fixed mesh this is the converged
//! solution of the hinged plate.

use faer::sparse::{SparseColMat, Triplet};
use fw_core::case::Case;
use fw_core::coupling::interface::{Side, pad_functionals};
use fw_core::coupling::{CouplingParams, HingeKinematics, interface_pads_on};
use fw_core::geometry::Geometry;
use fw_core::structure::eigen::lowest_eigenpairs;
use fw_core::structure::modes::default_shift;
use fw_core::structure::{LanczosParams, LinearFunctional, PlateMesh, assemble};

/// The lowest `n` natural frequencies [Hz] of the flat hinged chain of
/// `case`, solved monolithically; `penalty` scales the tie penalty (1e3–1e4:
/// the penalty error is then ≈ 1e-6 relative, while 1e5 and beyond push
/// cond(K − σM) past the Lanczos residual floor).
///
/// Panics on a folded case or a solver failure (a test helper).
pub fn monolithic_frequencies(case: &Case, n: usize, penalty: f64) -> Vec<f64> {
    assert!(
        case.components.iter().all(|c| c.fold_angle_deg == 0.0),
        "the monolithic reference is for flat chains"
    );
    let systems: Vec<_> = (0..case.components.len())
        .map(|i| assemble(&case.plate_spec(i)).unwrap())
        .collect();
    let mut off = vec![0usize];
    for s in &systems {
        off.push(off.last().unwrap() + s.dofs.n_equations);
    }
    let total = *off.last().unwrap();
    let mut kt = Vec::new();
    let mut mt = Vec::new();
    for (s, &o) in systems.iter().zip(&off) {
        for (mat, out) in [(&s.K, &mut kt), (&s.M, &mut mt)] {
            let m = mat.as_ref();
            let sym = m.symbolic();
            for j in 0..m.ncols() {
                for (&i, &v) in sym.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
                    out.push(Triplet::new(o + i, o + j, v));
                }
            }
        }
    }
    let geometry = Geometry::from_case(case);
    let meshes: Vec<&PlateMesh> = systems.iter().map(|s| &s.mesh).collect();
    let pads = interface_pads_on(&geometry, &meshes, &CouplingParams::default());
    // Sparse functional in the global equation numbering.
    let sparse = |k: usize, f: &LinearFunctional| -> Vec<(usize, f64)> {
        let full = f.nodal_vector(&systems[k].mesh).unwrap();
        full.iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .filter_map(|(g, v)| systems[k].dofs.equation[g].map(|e| (off[k] + e, *v)))
            .collect()
    };
    // Diagonal stiffness per global equation, to scale each tie's penalty.
    let mut kdiag = vec![0.0; total];
    for t in &kt {
        if t.row == t.col {
            kdiag[t.row] += t.val;
        }
    }
    let tie_penalty = |t: &[(usize, f64)]| -> f64 {
        let n2: f64 = t.iter().map(|(_, v)| v * v).sum();
        let e: f64 = t.iter().map(|(i, v)| kdiag[*i] * v * v).sum();
        penalty * e / (n2 * n2)
    };
    let mut add_outer = |t: &[(usize, f64)], s: f64| {
        for &(a, va) in t {
            for &(b, vb) in t {
                kt.push(Triplet::new(a, b, s * va * vb));
            }
        }
    };
    let diff = |a: Vec<(usize, f64)>, b: Vec<(usize, f64)>| -> Vec<(usize, f64)> {
        a.into_iter()
            .chain(b.into_iter().map(|(i, v)| (i, -v)))
            .collect()
    };
    for (h, hp) in geometry.hinges.iter().zip(&pads) {
        for pad in hp {
            let fi = pad_functionals(h, Side::Inboard, pad);
            let fo = pad_functionals(h, Side::Outboard, pad);
            for (ti, to) in fi.ties.iter().zip(&fo.ties) {
                let t = diff(sparse(h.inboard, &ti[0]), sparse(h.outboard, &to[0]));
                let a = tie_penalty(&t);
                add_outer(&t, a);
            }
            if h.kinematics == HingeKinematics::ThreeD
                && let (Some(ri), Some(ro)) = (&fi.point_rotation, &fo.point_rotation)
            {
                let t = diff(sparse(h.inboard, &ri[0]), sparse(h.outboard, &ro[0]));
                let a = tie_penalty(&t);
                add_outer(&t, a);
            }
            let g = diff(
                sparse(h.inboard, &fi.rotation),
                sparse(h.outboard, &fo.rotation),
            );
            add_outer(&g, h.stiffness);
        }
    }
    let K = SparseColMat::<usize, f64>::try_new_from_triplets(total, total, &kt).unwrap();
    let M = SparseColMat::<usize, f64>::try_new_from_triplets(total, total, &mt).unwrap();
    let sigma = default_shift(&case.plate_spec(0));
    let params = LanczosParams {
        // Residual tolerance: the penalty raises the residual floor of the
        // shift-invert solve; eigenvalue errors are O(residual²).
        tolerance: 1e-4,
        max_restarts: 100,
        ..LanczosParams::default()
    };
    let sol = lowest_eigenpairs(K.as_ref(), M.as_ref(), &[], n, sigma, &params).unwrap();
    sol.lambda
        .iter()
        .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}
