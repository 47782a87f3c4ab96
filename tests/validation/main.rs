//! Validation: one module per published case, named after it, each citing
//! its source and labelling every reference value as published (or as a
//! regression at a stated mesh). The heavy ones (dense reference sweeps,
//! whole-chain flutter) carry `#[ignore = "validation tier"]`: `cargo test`
//! skips them, `./scripts/test.sh` (CI) runs them with `--include-ignored`.

mod bertin_swept_wing;
mod code_aster_sdls02_skew_cantilever;
mod dihedral_wing;
mod duke_correlation;
mod duke_flutter;
mod duke_lco;
mod duke_table1;
mod lee_price_wong_cubic_pitch;
mod leissa_square_cantilever;
mod nafems_fv12_free_square;
mod nafems_fv16_cantilever_square;
mod osu_nastran_modes_flutter;
mod osu_thin_plate_flutter;
mod rectangular_wing_lift_slope;
mod shell_fe_duke;
mod theodorsen_high_aspect_ratio;
mod typical_section_flutter;
mod wagner_indicial_lift;
