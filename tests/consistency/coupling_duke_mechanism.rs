//! Zero hinge stiffness (issue 3, test b): the embedded duke case (Tang &
//! Dowell 2008, Sec. III) with K_A = 0 or K_B = 0 has a zero-frequency
//! mechanism — the outboard part rocking freely about the hinge line — which
//! is reported as such (`mechanism = true`, frequency exactly 0 in the
//! report and `fw modes --json`), not an error. Exact property of the model,
//! no tolerance on a published value.

use fw_core::case::Case;
use fw_core::pipeline;

fn with(k_a: &str, k_b: &str) -> Case {
    Case::duke()
        .with_overrides(&[
            ("B.hinge.stiffness".into(), k_a.into()),
            ("C.hinge.stiffness".into(), k_b.into()),
        ])
        .unwrap()
}

#[test]
fn zero_hinge_stiffness_gives_reported_mechanisms() {
    let base = Case::duke();
    let comps = pipeline::component_modes(&base).unwrap();
    let nominal = pipeline::system_modes(&base, &comps).unwrap();
    assert_eq!(nominal.n_mechanisms(), 0);
    assert_eq!(nominal.constraint_rank, 8);
    for (k_a, k_b, expect) in [("0.0", "0.18", 1), ("0.18", "0.0", 1), ("0.0", "0.0", 2)] {
        let case = with(k_a, k_b);
        let s = pipeline::system_modes(&case, &comps).unwrap();
        assert_eq!(s.n_mechanisms(), expect, "K_A = {k_a}, K_B = {k_b}");
        assert!(s.mechanism[..expect].iter().all(|&m| m));
        assert!(s.omega[..expect].iter().all(|&w| w == 0.0));
        // The elastic modes stay well away from zero.
        assert!(
            s.frequencies_hz()[expect] > 0.5,
            "{:?}",
            &s.frequencies_hz()[..4]
        );
        let rep = pipeline::modes_report(&case, &comps).unwrap();
        let sys = rep.system.as_ref().unwrap();
        assert_eq!(sys.mechanism.iter().filter(|&&m| m).count(), expect);
        assert_eq!(sys.frequencies_hz[0], 0.0);
        let json = serde_json::to_value(&rep).unwrap();
        assert_eq!(json["system"]["mechanism"][0], true);
        assert_eq!(json["system"]["frequencies_hz"][0], 0.0);
    }
}
