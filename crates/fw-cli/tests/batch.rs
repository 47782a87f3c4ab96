//! `fw batch` on the real binary: one JSON line per case in input order,
//! glob expansion, a failing case recorded while the batch goes on, and
//! the exit code (0 all ok, 1 some numerical failure, 2 some bad input,
//! bad input first). The cases are the duke case on the coarse 2Δx lattice
//! (tests/consistency/fast_sweep_accuracy.rs) over three speeds, to keep
//! the test cheap; the numerical failure is component C meshed 400 × 1,
//! on which the shift-invert Lanczos of its plate modes does not converge.

mod common;
use common::fw;
use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

/// A short speed grid, with the coarse lattice, for every case.
const SPEEDS: [&str; 2] = ["--speeds", "6:14:4"];

fn lines(o: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// A directory of case files: ok1/ok2 (duke), bad (negative thickness),
/// num (C meshed 400 × 1: no Lanczos convergence).
fn cases(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fw-batch-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let duke = String::from_utf8(fw(&["case"]).stdout).unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
    write("ok1.toml", &duke);
    write(
        "ok2.toml",
        &duke.replace("fold_angle = 0.0", "fold_angle = 30.0"),
    );
    let bad = duke.replacen("thickness = 2.38e-3", "thickness = -2.38e-3", 1);
    assert_ne!(bad, duke);
    write("bad.toml", &bad);
    let c = duke.rfind("mesh = [30, 30]").unwrap();
    let num = format!("{}mesh = [400, 1]{}", &duke[..c], &duke[c + 15..]);
    write("num.toml", &num);
    dir
}

fn arg(dir: &Path, name: &str) -> String {
    dir.join(name).display().to_string()
}

fn batch(extra: &[&str]) -> Output {
    let mut args = vec!["batch"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&common::COARSE_LATTICE);
    args.extend_from_slice(&SPEEDS);
    fw(&args)
}

#[test]
fn all_ok_gives_exit_0_and_the_sweep_results_in_glob_order() {
    let dir = cases("ok");
    let pattern = arg(&dir, "ok*.toml");
    let o = batch(&[&pattern]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let l = lines(&o);
    assert_eq!(l.len(), 2);
    assert_eq!(l[0]["path"], arg(&dir, "ok1.toml"));
    assert_eq!(l[1]["path"], arg(&dir, "ok2.toml"));
    // Each result is what `fw sweep --json` prints for that case.
    let mut single = vec!["sweep", "--json"];
    let ok2 = arg(&dir, "ok2.toml");
    single.push(&ok2);
    single.extend_from_slice(&common::COARSE_LATTICE);
    single.extend_from_slice(&SPEEDS);
    let one: Value = serde_json::from_slice(&fw(&single).stdout).unwrap();
    assert_eq!(l[1]["verb"], "sweep");
    assert_eq!(l[1]["result"], one);
    assert_ne!(l[0]["result"]["branches"], l[1]["result"]["branches"]);
}

#[test]
fn bad_input_and_numerical_failure_are_recorded_and_bad_input_wins() {
    let dir = cases("mixed");
    let missing = arg(&dir, "none*.toml");
    let args = [
        arg(&dir, "num.toml"),
        arg(&dir, "ok1.toml"),
        arg(&dir, "bad.toml"),
        missing.clone(),
        arg(&dir, "absent.toml"),
    ];
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = batch(&refs);
    assert_eq!(o.status.code(), Some(2));
    let l = lines(&o);
    let paths: Vec<&str> = l.iter().map(|x| x["path"].as_str().unwrap()).collect();
    assert_eq!(paths, refs, "one line per argument, in input order");
    assert_eq!(l[0]["error"]["kind"], "no_convergence", "{}", l[0]);
    assert!(
        l[0]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("Lanczos")
    );
    assert!(l[1]["result"]["critical"].is_object(), "{}", l[1]);
    assert_eq!(l[2]["error"]["kind"], "input");
    let msg = l[2]["error"]["message"].as_str().unwrap();
    assert!(
        msg.contains("components[0].thickness"),
        "names the key: {msg}"
    );
    assert_eq!(l[3]["error"]["kind"], "input");
    assert!(
        l[3]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("matches no file")
    );
    assert_eq!(l[4]["error"]["kind"], "input");
    assert!(
        l[4]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("cannot read")
    );
}

#[test]
fn numerical_failure_alone_gives_exit_1() {
    let dir = cases("num");
    let o = batch(&[&arg(&dir, "num.toml"), &arg(&dir, "ok1.toml")]);
    assert_eq!(o.status.code(), Some(1));
    let l = lines(&o);
    assert!(l[0].get("error").is_some() && l[1].get("result").is_some());
}

#[test]
fn modes_to_a_jsonl_file_with_a_summary_on_stdout() {
    let dir = cases("modes");
    let out = arg(&dir, "out.jsonl");
    let o = fw(&[
        "batch",
        &arg(&dir, "ok[12].toml"),
        "--verb",
        "modes",
        "--jsonl",
        &out,
        "--set",
        "lattice.panel_length=0.02032",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let l: Vec<Value> = text
        .lines()
        .map(|x| serde_json::from_str(x).unwrap())
        .collect();
    assert_eq!(l.len(), 2);
    let single: Value = serde_json::from_slice(
        &fw(&[
            "modes",
            "--json",
            &arg(&dir, "ok1.toml"),
            "--set",
            "lattice.panel_length=0.02032",
        ])
        .stdout,
    )
    .unwrap();
    assert_eq!(l[0]["verb"], "modes");
    assert_eq!(l[0]["result"], single);
    let summary = String::from_utf8_lossy(&o.stdout);
    assert_eq!(summary.lines().count(), 2, "{summary}");
    assert!(summary.contains("system modes [Hz]"));
}

#[test]
fn an_unwritable_jsonl_file_is_bad_input() {
    let o = fw(&[
        "batch",
        "x.toml",
        "--jsonl",
        "/nonexistent-dir-fw/out.jsonl",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("/nonexistent-dir-fw/out.jsonl") && err.contains("cannot write"));
}
