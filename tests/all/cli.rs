//! The `a2c` command line as its users meet it: `--help` lists every flag
//! from the field table, and the progress line on standard error leaves
//! standard output and the CSV as they are without it.
#![cfg(not(target_arch = "wasm32"))]
use a2c_playground::a2c::config::{fields, preset_names, Config};
use std::process::{Command, Output};

fn a2c(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_a2c")).args(args).output().expect("a2c runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8 output")
}

#[test]
fn help_lists_every_flag_with_its_doc_and_default() {
    let out = a2c(&["--help"]);
    assert!(out.status.success());
    let help = text(&out.stdout);
    // Docs are wrapped: compare with the lines joined.
    let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
    let defaults = Config::default().to_json_value();
    for field in fields() {
        assert!(help.contains(&format!("\n  --{} ", field.name)), "--{} is not listed", field.name);
        assert!(flat.contains(&field.doc.split_whitespace().collect::<Vec<_>>().join(" ")), "the doc of {}", field.name);
        let accepts = format!("Accepts {}. Default: {}.", field.kind.describe(), defaults[field.name]);
        assert!(flat.contains(&accepts), "{}: «{accepts}» is missing", field.name);
    }
    for flag in ["--preset NAME", "--total-timesteps N", "--log-interval UPDATES", "--csv FILE", "--quiet", "--progress", "--help"] {
        assert!(help.contains(&format!("\n  {flag}\n")), "{flag} is not listed");
    }
    assert!(preset_names().iter().all(|p| flat.contains(p)));
    assert!(flat.contains("when standard error is a terminal"));
    assert!(help.lines().all(|l| l.chars().count() <= 100 || !l.contains(' ')), "a line is longer than 100");
    assert!(out.stderr.is_empty());
}

#[test]
fn a_bad_flag_names_itself_and_fails() {
    let out = a2c(&["--n_envs", "0"]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("n_envs must be an integer from 1 to 256"));
    let out = a2c(&["--quiet=yes"]);
    assert!(text(&out.stderr).contains("--quiet takes no value"));
}

/// The run's lines with the FPS, which is wall-clock time, left out.
fn without_fps(stdout: &str) -> Vec<String> {
    stdout.lines().map(|l| l.split(" | FPS:").next().unwrap_or(l).to_string()).collect()
}

/// The CSV with its fps column left out.
fn csv_without_fps(path: &std::path::Path) -> Vec<Vec<String>> {
    let csv = std::fs::read_to_string(path).unwrap();
    let fps = csv.lines().next().unwrap().split(',').position(|c| c == "fps").expect("an fps column");
    csv.lines().map(|l| l.split(',').enumerate().filter(|&(i, _)| i != fps).map(|(_, c)| c.to_string()).collect()).collect()
}

#[test]
fn progress_goes_to_stderr_and_changes_neither_stdout_nor_the_csv() {
    let dir = std::env::temp_dir().join(format!("a2c-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |flag: &str, csv: &str| {
        let path = dir.join(csv);
        let args = ["--preset", "fast", "--total-timesteps", "3000", "--log-interval", "5", flag, "--csv"];
        let out = a2c(&[&args[..], &[path.to_str().unwrap()]].concat());
        assert!(out.status.success(), "{}", text(&out.stderr));
        (text(&out.stdout), text(&out.stderr), csv_without_fps(&path))
    };
    let (shown, progress, shown_csv) = run("--progress", "shown.csv");
    let (quiet, nothing, quiet_csv) = run("--quiet", "quiet.csv");
    assert_eq!(without_fps(&shown), without_fps(&quiet));
    assert!(shown.lines().count() > 3 && shown.contains("Training complete!"));
    assert!(!shown.contains("ETA"));
    assert_eq!(shown_csv, quiet_csv);
    assert!(progress.contains("env steps") && progress.contains("mean reward") && progress.contains("ETA"), "{progress}");
    assert!(progress.ends_with("\r\x1b[K"), "the line is cleared at the end");
    assert!(nothing.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}
