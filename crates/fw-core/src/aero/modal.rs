//! The structure's mode shapes at the lattice's points: the modal inputs
//! ([`ModalSamples`]) of Eqs. (13) and (18), from the component modes of the
//! structure stage and a modal basis in their coordinates.

use faer::Mat;

use crate::error::{Error, Result};
use crate::structure::PlateModes;

use super::lattice::Lattice;
use super::unsteady::ModalSamples;

/// Sample modes given in the coordinates of the component modes at the
/// lattice points: mode r is `Σ_i T[off_c + i, r] φ_{c,i}` on component c
/// (T = Π for system modes, T = I for the component modes themselves);
/// w and ∂w/∂ζ at the collocation points, w at the vortex points, in each
/// component frame.
pub fn sample_modes(
    lattice: &Lattice,
    component_modes: &[PlateModes],
    offsets: &[usize],
    T: &Mat<f64>,
) -> Result<ModalSamples> {
    let pts = lattice.sample_points();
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
