//! # foldwing core
//!
//! Aeroelastic stability (flutter, divergence) of folding wings by the method
//! of Tang & Dowell, "Theoretical and Experimental Aeroelastic Study for
//! Folding Wing Structures", J. Aircraft 45(4), 2008 ("the paper").
//!
//! The pipeline, one module per physical stage, data flowing one way:
//!
//! 1. [`case`] — the case file (TOML): schema, defaults, validation with key
//!    paths, `--set` overrides, the embedded `duke` reference case.
//! 2. [`geometry`] — planforms of the components, fold transforms
//!    (Eqs. 1–2), hinge lines and attachment points, in the global frame xyz
//!    (x streamwise aft, y spanwise outboard, z up).
//! 3. [`structure`] — plate finite elements of each component and their
//!    natural modes (the paper used ANSYS), in the component frame ζηξ.
//! 4. `coupling` — component mode synthesis across the hinges (Eqs. 3–10).
//! 5. `aero` — the unsteady vortex lattice on the folded surface (Eqs. 11–18).
//! 6. `aeroelastic` — the discrete-time state space (Eqs. 19–20), the
//!    eigen-sweep over airspeed, flutter and divergence, parametric studies.
//! 7. `timedomain` — the coupled system marched in time (Eq. 19) with
//!    nonlinear hinge springs: limit-cycle oscillations (`fw simulate`,
//!    `fw lco`).
//! 8. `report` — the result types behind the JSON, CSV and Python shapes.
//!
//! Beside the pipeline, [`calibrate`] fits free case inputs to measured
//! natural frequencies (model updating, `fw calibrate`) by running the
//! structure and coupling stages many times.
//!
//! # Parallelism
//! fw-core's parallelism is rayon's, over what is independent: components,
//! speeds of the dense sweep, values of a study, branch roots, influence
//! columns (the caller's rayon pool; `fw --threads` sizes it). faer is
//! built without its rayon feature, so its kernels run sequentially (faer's
//! default `Par::Seq`); no fw-core function sets any process-global state,
//! and a host process (Python) finds faer's settings as it left them.
//! Results do not depend on the thread count (tests/consistency/sweep_threads.rs).
#![allow(non_snake_case)]

pub mod aero;
pub mod aeroelastic;
pub mod calibrate;
pub mod case;
pub mod coupling;
pub mod error;
pub mod geometry;
mod keyword;
pub mod pipeline;
pub mod report;
mod smallmat;
pub mod structure;
pub mod timedomain;

pub use error::{Error, Result};
