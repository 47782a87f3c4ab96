//! `fw calibrate` on the real binary: the bad-input contract (exit 2, one
//! line naming the key), no convergence (exit 1 with the best point), and
//! one small fit on a coarse duke case writing the calibrated TOML.

mod common;
use common::fw;
use std::path::PathBuf;
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A file in a fresh temporary directory for this test.
fn temp_file(test: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fw-calibrate-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const GOOD: &str = "[[configurations]]\nname = \"a\"\nfrequencies_hz = [3.0, 12.0]\n";

fn assert_input_error(o: &Output, key: &str) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let err = stderr(o);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(
        err.starts_with("error: ") && err.contains(key),
        "names {key}: {err}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn bad_input_exits_2_naming_the_key() {
    let bad = temp_file(
        "bad",
        "bad.toml",
        "[[configurations]]\nname = \"a\"\nfrequencies_hz = [3.0, -1.0]\n",
    );
    let good = temp_file("bad", "good.toml", GOOD);
    let override_bad = temp_file(
        "bad",
        "set.toml",
        "[[configurations]]\nname = \"a\"\nset = { \"C.fold_angle\" = 95.0 }\nfrequencies_hz = [3.0]\n",
    );
    let syntax = temp_file(
        "bad",
        "syntax.toml",
        "[[configurations]]\nname = = \"a\"\nfrequencies_hz = [3.0]\n",
    );
    let typed = temp_file(
        "bad",
        "typed.toml",
        "[[configurations]]\nname = \"a\"\nfrequencies_hz = \"fast\"\n",
    );
    let (bad, good, override_bad, syntax, typed) = (
        bad.to_str().unwrap(),
        good.to_str().unwrap(),
        override_bad.to_str().unwrap(),
        syntax.to_str().unwrap(),
        typed.to_str().unwrap(),
    );
    for (args, key) in [
        (
            vec!["--measured", bad, "--free", "C.span=0.1:0.2"],
            "configurations[0].frequencies_hz[1]",
        ),
        (
            vec!["--measured", syntax, "--free", "C.span=0.1:0.2"],
            "line 2",
        ),
        (
            vec!["--measured", typed, "--free", "C.span=0.1:0.2"],
            "frequencies_hz",
        ),
        (
            vec!["--measured", good, "--free", "B.material=0:1"],
            "B.material",
        ),
        (
            vec!["--measured", good, "--free", "B.span=low:0.3"],
            "B.span",
        ),
        (
            vec!["--measured", good, "--free", "B.mesh[0]=1:40"],
            "B.mesh[0]",
        ),
        (
            vec!["--measured", good, "--free", "B.span=0.3:0.1"],
            "B.span",
        ),
        (
            vec!["--measured", good, "--free", "B.span=0.2:0.2"],
            "B.span",
        ),
        (
            vec!["--measured", good, "--free", "B.span=0.2:0.3"],
            "B.span",
        ),
        (
            vec!["--measured", good, "--free", "B.span=0.1:0.3:0.5"],
            "B.span",
        ),
        (vec!["--measured", good, "--free", "B.span"], "--free"),
        (
            vec!["--measured", good, "--free", "C.span=0.1:0.2", "--use", "b"],
            "--use",
        ),
        (
            vec!["--measured", override_bad, "--free", "C.span=0.1:0.2"],
            "configurations[0].set.C.fold_angle",
        ),
        (
            vec![
                "--measured",
                "/nonexistent/m.toml",
                "--free",
                "C.span=0.1:0.2",
            ],
            "/nonexistent/m.toml",
        ),
    ] {
        let mut a = vec!["calibrate"];
        a.extend(args);
        assert_input_error(&fw(&a), key);
    }
}

#[test]
fn no_convergence_exits_1_with_the_best_point() {
    let good = temp_file("noconv", "good.toml", GOOD);
    let mut a = vec!["calibrate"];
    a.extend(common::COARSE_PLATES);
    a.extend([
        "--measured",
        good.to_str().unwrap(),
        "--free",
        "B.span=0.1:0.3,C.span=0.1:0.3",
        "--patience",
        "1",
        "--samples",
        "0",
    ]);
    let o = fw(&a);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("did not converge") && err.contains("best point found: B.span = "),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn a_small_fit_writes_json_and_the_labelled_case() {
    let good = temp_file("fit", "good.toml", GOOD);
    let out = good.with_file_name("calibrated.toml");
    let mut a = vec!["calibrate"];
    a.extend(common::COARSE_PLATES);
    a.extend([
        "--measured",
        good.to_str().unwrap(),
        "--free",
        "C.span=0.08:0.3",
        "--samples",
        "0",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let o = fw(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["parameters"][0]["path"], "C.span");
    assert_eq!(v["residuals"][0]["modes"].as_array().unwrap().len(), 2);
    let fitted = v["parameters"][0]["value"].as_f64().unwrap();
    // --set overrides are not in the source text: the whole case is written,
    // the label in the header; it parses back with the fitted value.
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("[calibrated]") && text.contains("C.span = "),
        "{text}"
    );
    let case = fw_core::case::Case::from_toml_str(&text).unwrap();
    assert_eq!(case.components[2].span, fitted);
    assert_eq!(case.components[2].mesh, [8, 8]);
}
