//! The command line on bad arguments (issue 13): every number is checked where it
//! enters and fails with a diagnostic and exit 2, never a panic, an abort or a result
//! from garbage; closed pipes end quietly; outputs keep modes and never replace inputs.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::support::root;

fn path(rel: &str) -> String {
    root().join(rel).display().to_string()
}

fn capel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_capel"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2 with `needle` (a diagnostic code or text) on standard error, and no panic.
fn fails_with(args: &[&str], needle: &str) {
    let o = capel(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "capel {args:?}: {err}");
    assert!(
        err.contains(needle),
        "capel {args:?}: no `{needle}` in {err}"
    );
    assert!(!err.contains("panicked"), "capel {args:?}: {err}");
}

/// Two experiences of the furniture domain.
fn tiny_data(dir: &Path) -> String {
    let p = dir.join("tiny.jsonl");
    std::fs::write(
        &p,
        "{\"object\":\"o1\",\"direction\":[1,0,0],\"before\":[\"(plane o1)\",\"(jointClosed o1)\"],\"after\":[\"(plane o1)\",\"(jointOpen o1)\"]}\n\
         {\"object\":\"o1\",\"direction\":[-1,0,0],\"before\":[\"(plane o1)\",\"(jointClosed o1)\"],\"after\":[\"(plane o1)\",\"(jointClosed o1)\"]}\n",
    )
    .unwrap();
    p.display().to_string()
}

const DOMAIN: &str = "domains/furniture/domain.capel";
const SCENARIO: &str = "domains/furniture/box-handle.scenario";

#[test]
fn act_without_direction_is_a_usage_error() {
    fails_with(
        &[
            "act",
            &path(SCENARIO),
            "--config",
            "locked",
            "--object",
            "o3",
        ],
        "--direction",
    );
}

#[test]
fn act_on_a_non_graspable_object_is_refused() {
    fails_with(
        &[
            "act",
            &path(SCENARIO),
            "--config",
            "locked",
            "--object",
            "o2",
            "--direction",
            "1",
            "0",
            "0",
        ],
        "capel::act::not-graspable",
    );
}

#[test]
fn act_with_a_zero_direction_is_refused() {
    fails_with(
        &[
            "act",
            &path(SCENARIO),
            "--config",
            "locked",
            "--object",
            "o3",
            "--direction",
            "0",
            "0",
            "0",
        ],
        RANGE,
    );
}

/// Each `(argument, code)` makes `capel VERB tiny.jsonl --domain D ARG -o m.rules` fail
/// with `code`, and writes no model.
fn learning_fails(verb: &str, cases: &[(&str, &str)]) {
    let dir = tempfile::tempdir().unwrap();
    let data = tiny_data(dir.path());
    let out = dir.path().join("m.rules").display().to_string();
    for (arg, code) in cases {
        fails_with(
            &[verb, &data, "--domain", &path(DOMAIN), arg, "-o", &out],
            code,
        );
    }
    assert!(!Path::new(&out).exists());
}

const RANGE: &str = "capel::args::range";

#[test]
fn learn_weights_must_be_finite_and_in_range() {
    learning_fails(
        "learn",
        &[
            ("--alpha=NaN", RANGE),
            ("--alpha=inf", RANGE),
            ("--alpha=1e308", RANGE),
            ("--alpha=-1", RANGE),
            ("--beta=NaN", RANGE),
        ],
    );
}

#[test]
fn learn_k_from_one_to_the_number_of_experiences() {
    learning_fails("learn", &[("--k=0", RANGE), ("--k=3", "capel::learn::k")]);
}

#[test]
fn learn_rules_p_min_strictly_between_zero_and_one() {
    learning_fails(
        "learn-rules",
        &[
            ("--p-min=0", RANGE),
            ("--p-min=2", RANGE),
            ("--p-min=-1", RANGE),
            ("--p-min=NaN", RANGE),
            ("--p-min=1", RANGE),
        ],
    );
}

#[test]
fn output_equal_to_an_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let data = tiny_data(dir.path());
    let before = std::fs::read(&data).unwrap();
    fails_with(
        &[
            "learn",
            &data,
            "--domain",
            &path(DOMAIN),
            "--k",
            "1",
            "-o",
            &data,
        ],
        "capel::args::output-is-input",
    );
    fails_with(
        &["learn-rules", &data, "--domain", &path(DOMAIN), "-o", &data],
        "capel::args::output-is-input",
    );
    assert_eq!(
        std::fs::read(&data).unwrap(),
        before,
        "the data was overwritten"
    );
}

#[test]
fn eval_counts_are_at_least_one_and_k_ranges_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep").display().to_string();
    let sc = path(SCENARIO);
    fails_with(
        &["eval", &sc, "--k", "1..100000000000", "-o", &out],
        "K range",
    );
    fails_with(&["eval", &sc, "--experiences", "0", "-o", &out], RANGE);
    fails_with(&["eval", &sc, "-n", "0", "-o", &out], RANGE);
    fails_with(&["eval", &sc, "--datasets", "0", "-o", &out], RANGE);
    fails_with(&["eval", &sc, "--inits", "0", "-o", &out], RANGE);
    fails_with(&["eval", &sc, "-n", "5", "--k", "5..9", "-o", &out], RANGE);
    assert!(!Path::new(&out).join("runs.csv").exists());
}

/// A dataset an earlier sweep left in the output directory is checked like a new one:
/// its size against `--experiences` and the largest K.
#[test]
fn eval_checks_a_reused_dataset_against_k_and_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    std::fs::create_dir_all(out.join("data")).unwrap();
    let data = out.join("data/box-handle-1.jsonl");
    let sc = path(SCENARIO);
    let o = capel(&["collect", &sc, "-n", "3", "-o", &data.display().to_string()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = out.display().to_string();
    let sweep = [
        "eval",
        &sc,
        "--datasets",
        "1",
        "--inits",
        "1",
        "--strategies",
        "random",
    ];
    let with = |extra: &[&'static str]| -> Vec<String> {
        sweep
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .chain(["-o".to_string(), out.clone()])
            .collect()
    };
    let args = with(&["--k", "5"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    fails_with(&args, "than K = 5");
    let args = with(&["--k", "2", "-n", "4"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    fails_with(&args, "asks for 4");
    assert!(
        !Path::new(&out)
            .join("runs")
            .join("box-handle-d1-random-k2-i1.json")
            .exists()
    );
}

#[test]
fn plan_discount_and_samples_checked() {
    let model = path("tests/fixtures/rules/box-handle-hand.rules");
    let sc = path(SCENARIO);
    for bad in [
        ["--discount", "NaN"],
        ["--discount", "0"],
        ["--samples", "0"],
        ["--horizon", "0"],
    ] {
        fails_with(
            &["plan", &model, &sc, "--task", "open-door", bad[0], bad[1]],
            RANGE,
        );
    }
}

#[test]
fn closed_pipes_end_quietly() {
    let a = path("tests/fixtures/rules/box-handle-hand.rules");
    let b = path("tests/fixtures/rules/latches-hand.rules");
    let files: Vec<String> = std::fs::read_dir(root().join("tests/fixtures/rules"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rules"))
        .map(|p| p.display().to_string())
        .collect();
    let mut fmt = vec!["fmt".to_string()];
    for _ in 0..20 {
        fmt.extend(files.iter().cloned());
    }
    for (args, code) in [(vec!["diff".to_string(), a, b], 1), (fmt, 0)] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_capel"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end at once, as `| true` does.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "capel {}: {err}", args[0]);
        assert!(!err.contains("panicked"), "capel {}: {err}", args[0]);
    }
}

#[test]
fn reading_stops_at_the_size_limit() {
    let o = capel(&["check", "/dev/zero"]);
    let err = stderr(&o);
    assert_ne!(o.status.code(), Some(0));
    assert!(err.contains("capel::io::too-large"), "{err}");
}

#[cfg(unix)]
#[test]
fn outputs_keep_the_mode_of_the_file_or_the_umask() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    // fmt --write keeps an existing file's mode.
    let file = dir.path().join("domain.capel");
    std::fs::write(
        &file,
        "(domain d (:types plane) (:predicates (jointOpen ?o)) (:action push ?o))\n",
    )
    .unwrap();
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o644)).unwrap();
    let o = capel(&["fmt", "--write", &file.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("reformatted"), "{}", stderr(&o));
    assert_eq!(mode(&file), 0o644);
    // A new output gets the mode any new file gets here (the umask's).
    let reference = dir.path().join("reference");
    std::fs::File::create(&reference).unwrap();
    let out = dir.path().join("symbols.dat");
    let o = capel(&[
        "convert",
        &file.display().to_string(),
        "-o",
        &out.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(mode(&out), mode(&reference));
}

#[test]
fn dash_reads_standard_input_and_json_reports_problems() {
    let o = capel_stdin(
        &["check", "--format", "json", "-"],
        b"(domain d (:types plane plane) (:action push ?o))\n",
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["ok"], false);
    let problems = v["problems"].as_array().unwrap();
    assert!(!problems.is_empty());
    assert!(problems[0]["code"].as_str().unwrap().starts_with("capel::"));
    assert_eq!(problems[0]["file"], "-");
}

#[test]
fn completions_and_man_page() {
    let o = capel(&["completions", "bash"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("capel"));
    let o = capel(&["man"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains(".TH"));
    let o = capel(&["man", "learn"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("alpha"));
}

#[test]
fn learn_finds_the_only_domain_and_writes_to_standard_output() {
    // No `--domain`: the data's directory (under target/) and its parents up to the
    // repository hold no domain file; the repository's `domains/furniture/` holds one.
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let data = tiny_data(dir.path());
    let o = capel(&["learn", &data, "--k", "1", "-o", "-"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with("(model learned"), "{text}");
    assert!(text.contains(":domain furniture"), "{text}");
}

#[test]
fn diff_and_plan_report_json() {
    let a = path("tests/fixtures/rules/box-handle-hand.rules");
    let b = path("tests/fixtures/rules/latches-hand.rules");
    let o = capel(&["diff", &a, &b, "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["equal"], false);
    assert!(!v["entries"].as_array().unwrap().is_empty());
    let o = capel(&["diff", &a, &a, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));

    let o = capel(&[
        "plan",
        &a,
        &path(SCENARIO),
        "--task",
        "open-door",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["ok"], true);
    assert_eq!(v["goal"], "(and (jointOpen o2))");
    assert!(v["value"].as_f64().unwrap() > 0.0);
    assert!(!v["steps"].as_array().unwrap().is_empty());
}

#[test]
fn check_settle_reports_a_configuration_that_falls_and_collect_refuses_it() {
    let lid = path("tests/fixtures/expect/config-does-not-hold.scenario");
    // Without --settle the file checks clean: nothing is simulated.
    assert_eq!(capel(&["check", &lid]).status.code(), Some(0));
    let o = capel(&["check", "--settle", &lid]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("capel::check::settle") && err.contains("lid-open"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lid.jsonl").display().to_string();
    fails_with(
        &["collect", &lid, "-n", "2", "-o", &out],
        "capel::check::settle",
    );
    assert!(
        !Path::new(&out).exists(),
        "collect wrote data from an unsettled scene"
    );
    // The shipped scenarios settle.
    let shipped = path("domains/furniture/box-handle.scenario");
    assert_eq!(
        capel(&["check", "--settle", &shipped]).status.code(),
        Some(0)
    );
}

#[test]
fn convert_checks_every_output_before_writing_one() {
    let dir = tempfile::tempdir().unwrap();
    let data = tiny_data(dir.path());
    let out = dir.path().join("data.dat");
    let symbols = dir.path().join("symbols.dat");
    let args = [
        "convert",
        &data,
        "-o",
        &out.display().to_string(),
        "--symbols",
        &symbols.display().to_string(),
    ];
    let o = capel(&args);
    assert_ne!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("capel::convert::domain"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists() && !symbols.exists(), "an output was written");
    let mut with_domain = args.to_vec();
    let domain = path(DOMAIN);
    with_domain.extend(["--domain", &domain]);
    let o = capel(&with_domain);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.exists() && symbols.exists());
}

/// `capel ARGS` with `input` on standard input.
fn capel_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_capel"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn convert_reads_standard_input_once() {
    // Standard input can be read once: the kind is detected from the same text the
    // conversion reads (it used to read again and find nothing).
    let dir = tempfile::tempdir().unwrap();
    let data = tiny_data(dir.path());
    let model = path("tests/fixtures/rules/box-handle-hand.rules");
    for (input, extra) in [
        (path(DOMAIN), vec![]),
        (data, vec![]),
        (model, vec!["--domain".to_string(), path(DOMAIN)]),
    ] {
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        let from_file = dir.path().join("from-file");
        let from_stdin = dir.path().join("from-stdin");
        let mut args = vec!["convert", input.as_str(), "-o"];
        let file_out = from_file.display().to_string();
        args.push(&file_out);
        args.extend(&extra);
        let o = capel(&args);
        assert_eq!(o.status.code(), Some(0), "{input}: {}", stderr(&o));
        let stdin_out = from_stdin.display().to_string();
        let mut args = vec!["convert", "-", "-o", stdin_out.as_str()];
        args.extend(&extra);
        let o = capel_stdin(&args, &std::fs::read(&input).unwrap());
        assert_eq!(o.status.code(), Some(0), "{input} on stdin: {}", stderr(&o));
        let (a, b) = (
            std::fs::read(&from_file).unwrap(),
            std::fs::read(&from_stdin).unwrap(),
        );
        assert!(!a.is_empty(), "{input}: empty conversion");
        assert_eq!(a, b, "{input}: standard input converts differently");
    }
}

/// The help of flag `flag` in `capel VERB --help`: its line and the lines indented under
/// it, or `None` when the verb has no such flag.
fn flag_help(verb: &str, flag: &str) -> Option<String> {
    let o = capel(&[verb, "--help"]);
    assert!(o.status.success(), "capel {verb} --help: {}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut lines = text.lines().skip_while(|l| {
        let t = l.trim_start();
        !(t.starts_with(flag) && (t.len() == flag.len() || t[flag.len()..].starts_with(' ')))
    });
    let first = lines.next()?;
    let indent = first.len() - first.trim_start().len();
    let rest = lines.take_while(|l| l.trim().is_empty() || l.len() - l.trim_start().len() > indent);
    Some(
        std::iter::once(first)
            .chain(rest)
            .flat_map(str::split_whitespace)
            .collect::<Vec<_>>()
            .join(" "),
    )
}

#[test]
fn shared_flags_read_the_same_in_every_verb() {
    let verbs = [
        "check",
        "test",
        "learn-rules",
        "sample",
        "score",
        "learn",
        "collect",
        "act",
        "render",
        "plan",
        "export",
        "eval",
        "demo",
        "convert",
        "diff",
    ];
    for (flag, at_least) in [
        ("--domain <DOMAIN>", 13),
        ("--format <FORMAT>", 6),
        ("--prior <PRIOR>", 3),
        ("--final <FINAL_MODELS>", 2),
        ("--final-alpha <FINAL_ALPHA>", 2),
        ("--planner <PLANNER>", 2),
    ] {
        let helps: Vec<(&str, String)> = verbs
            .iter()
            .filter_map(|v| flag_help(v, flag).map(|h| (*v, h)))
            .collect();
        assert!(
            helps.len() >= at_least,
            "{flag}: only {} verbs have it: {helps:?}",
            helps.len()
        );
        // `capel export --format` chooses the export format: another flag of that name.
        let reports: Vec<&(&str, String)> = helps.iter().filter(|(v, _)| *v != "export").collect();
        for (verb, help) in &reports {
            assert_eq!(
                help, &reports[0].1,
                "{flag} reads differently in `capel {verb}` and `capel {}`",
                reports[0].0
            );
        }
    }
}

/// Experience files are read as a stream: one larger than the 256 MiB that bounds
/// domains, scenarios and models is read to its end, a malformed line deep in it is
/// reported with its number before any learning starts, and no model is written.
#[test]
fn a_bad_line_deep_in_a_large_experience_file_stops_learning_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(tiny_data(dir.path())).unwrap();
    let data = dir.path().join("large.jsonl");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&data).unwrap());
    f.write_all(good.as_bytes()).unwrap();
    // 270 MiB of blank lines (skipped as blank), then the malformed line.
    let blank = format!("{}\n", " ".repeat(1023));
    let blanks = 270 * 1024;
    for _ in 0..blanks {
        f.write_all(blank.as_bytes()).unwrap();
    }
    f.write_all(b"{\"object\": \"o1\", \"direction\": [1, 0]}\n")
        .unwrap();
    f.write_all(good.as_bytes()).unwrap();
    drop(f);
    assert!(std::fs::metadata(&data).unwrap().len() > capel::io::MAX_READ);
    let bad_line = 2 + blanks + 1;
    let model = dir.path().join("model.rules");
    let d = data.display().to_string();
    let m = model.display().to_string();
    for verb in ["learn", "learn-rules"] {
        let o = capel(&[verb, &d, "--domain", &path(DOMAIN), "-o", &m]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{verb}: {err}");
        assert!(
            err.contains(&format!("{d}:{bad_line}: not an experience")),
            "{verb}: {err}"
        );
        assert!(!err.contains("too-large"), "{verb}: {err}");
        assert!(!model.exists(), "{verb} wrote a model");
    }
    // The same file with the malformed line mended is read to its end and learned from.
    let text = std::fs::read_to_string(&data)
        .unwrap()
        .replace("{\"object\": \"o1\", \"direction\": [1, 0]}\n", "\n");
    std::fs::write(&data, text).unwrap();
    let o = capel(&[
        "learn-rules",
        &d,
        "--domain",
        &path(DOMAIN),
        "--alpha",
        "0.5",
        "-o",
        &m,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(model.exists());
}
