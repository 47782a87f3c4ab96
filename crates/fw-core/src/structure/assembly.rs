//! Assembly of the global stiffness and mass matrices.
//!
//! `K = Σₑ Lₑᵀ Kₑ Lₑ`, `M = Σₑ Lₑᵀ Mₑ Lₑ` over the DKQ/ACM elements of
//! [`super::element`], stored as faer sparse column matrices (both
//! triangles, duplicates summed). K and M share one sparsity pattern
//! (the same element connectivity): the entries' positions are sorted once
//! and both matrices' values summed in that order. A clamped root (η = 0)
//! is imposed by eliminating all three dofs of its nodes; a free plate
//! keeps every dof.

use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat};

use crate::error::{Error, Result};

use super::element::{NDOF, acm_mass, dkq_stiffness};
use super::mesh::PlateMesh;
use super::{PlateSpec, Support};

/// Map from nodal dofs (`3·node + k`, see [`super`]) to equation numbers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofMap {
    /// Equation of each nodal dof, `None` where eliminated by the support.
    pub equation: Vec<Option<usize>>,
    /// Number of equations (size of K and M).
    pub n_equations: usize,
}

impl DofMap {
    /// Number of nodal dofs, 3 per node.
    pub fn n_dofs(&self) -> usize {
        self.equation.len()
    }

    /// Full nodal vector (zeros at eliminated dofs) from an equation vector.
    pub fn expand(&self, x: &[f64]) -> Vec<f64> {
        self.equation
            .iter()
            .map(|e| e.map_or(0.0, |k| x[k]))
            .collect()
    }

    /// Equation vector from a full nodal vector.
    pub fn restrict(&self, full: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.n_equations];
        for (g, e) in self.equation.iter().enumerate() {
            if let Some(k) = e {
                x[*k] = full[g];
            }
        }
        x
    }
}

/// The assembled plate: mesh, dof map and the two matrices.
#[derive(Debug, Clone)]
pub struct PlateSystem {
    /// The mesh.
    pub mesh: PlateMesh,
    /// Nodal dof → equation.
    pub dofs: DofMap,
    /// Stiffness K (n_equations²) [N/m on w dofs].
    pub K: SparseColMat<usize, f64>,
    /// Consistent mass M (n_equations²) [kg on w dofs].
    pub M: SparseColMat<usize, f64>,
}

/// Assemble K and M of a plate (validates the spec first).
pub fn assemble(spec: &PlateSpec) -> Result<PlateSystem> {
    let mesh = PlateMesh::new(spec)?;
    let n_nodes = mesh.n_nodes();
    let mut equation = vec![None; 3 * n_nodes];
    let mut n_eq = 0;
    for (node, p) in mesh.nodes.iter().enumerate() {
        let clamped = spec.support == Support::Clamped && p[1] == 0.0;
        if !clamped {
            for k in 0..3 {
                equation[3 * node + k] = Some(n_eq);
                n_eq += 1;
            }
        }
    }
    let dofs = DofMap {
        equation,
        n_equations: n_eq,
    };
    let D = spec.flexural_rigidity();
    let nu = spec.poisson_ratio;
    let rho_h = spec.areal_density();
    let cap = mesh.elements.len() * NDOF * NDOF;
    let mut at = Vec::with_capacity(cap);
    let mut kt = Vec::with_capacity(cap);
    let mut mt = Vec::with_capacity(cap);
    for (e, conn) in mesh.elements.iter().enumerate() {
        let xy = mesh.element_coords(e);
        let Ke = dkq_stiffness(&xy, D, nu);
        let Me = acm_mass(&xy, rho_h);
        let eqs: [Option<usize>; NDOF] =
            std::array::from_fn(|a| dofs.equation[3 * conn[a / 3] + a % 3]);
        for a in 0..NDOF {
            let Some(r) = eqs[a] else { continue };
            for b in 0..NDOF {
                let Some(c) = eqs[b] else { continue };
                at.push(Pair::new(r, c));
                kt.push(Ke[a][b]);
                mt.push(Me[a][b]);
            }
        }
    }
    if kt.iter().chain(mt.iter()).any(|v| !v.is_finite()) {
        return Err(Error::Numerical {
            what: "non-finite entry in the plate stiffness or mass".into(),
        });
    }
    let numerical = |what: String| Error::Numerical { what };
    let (pattern, order) = SymbolicSparseColMat::<usize>::try_new_from_indices(n_eq, n_eq, &at)
        .map_err(|e| numerical(format!("the sparsity pattern of the plate matrices: {e:?}")))?;
    let build = |v: &[f64], name: &str| {
        SparseColMat::<usize, f64>::new_from_argsort(pattern.clone(), &order, v)
            .map_err(|e| numerical(format!("building the sparse {name} matrix: {e:?}")))
    };
    let K = build(&kt, "stiffness")?;
    let M = build(&mt, "mass")?;
    Ok(PlateSystem { mesh, dofs, K, M })
}
