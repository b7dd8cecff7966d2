//! Third-party judges of the PPDDL export (`tests/interop/ppddl_judge.py`: pddlgym, plado,
//! Fast Downward, the build up-fast-downward ships): every export parses, pddlgym's successor
//! distributions equal capel's in the task states and the states capel's plans reach,
//! pddlgym steps the box-handle and the relational latches tasks to their goals with
//! capel's plans, and Fast Downward's plan on the all-outcomes determinisation is capel's
//! (or as short, or shorter and valid under capel's semantics) on every task capel can
//! solve. Models: the hand-written box-handle model, a hand-written latches model over a
//! domain with the binary `partOf`, and 10 models learned with `capel learn` (seeds
//! 1..=10) for every scenario in `domains/furniture/`. The Python tools come from the venv
//! `.ci/run` creates; outside CI the test is skipped when they are missing.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "test code: a failure should stop the run"
)]

use std::path::{Path, PathBuf};
use std::process::Command;

use capel::execute::scene_task;
use capel::logic::State;
use capel::plan::{Goal, Planner, PradaParams, plan, successors};
use capel::ppddl::{PpddlForm, PpddlTask, ppddl_domain, ppddl_domain_name, ppddl_problem};
use capel::sim::Scene;
use capel::syntax::ast::{Domain, Model};
use capel::syntax::{parse_domain, parse_formula, parse_model, parse_scenario};
use serde_json::{Value, json};

const MODELS_PER_SCENARIO: u64 = 10;
/// States per task whose ground actions are compared (the start and what plans reach).
const MAX_STATES: usize = 4;

use crate::support::{capel_ok, root};

fn judges_available() -> bool {
    let ok = Command::new("python3")
        .args([
            "-c",
            "import pddlgym.parser, plado.parser, unified_planning, up_fast_downward",
        ])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "pddlgym, plado, unified-planning and up-fast-downward must be installed in CI \
             (.ci/run installs .ci/requirements.txt into a venv)"
        );
        eprintln!(
            "skipped: python3 cannot import pddlgym, plado, unified_planning (pip install -r .ci/requirements.txt)"
        );
    }
    ok
}

fn read_domain(path: &Path) -> Domain {
    parse_domain(
        &std::fs::read_to_string(path).unwrap(),
        &path.display().to_string(),
    )
    .unwrap()
}

fn read_model(path: &Path) -> Model {
    parse_model(
        &std::fs::read_to_string(path).unwrap(),
        &path.display().to_string(),
    )
    .unwrap()
}

/// One planning task in capel's terms.
struct Problem {
    task: PpddlTask,
    /// Solve with the planner and compare with Fast Downward.
    fd: bool,
    /// Step with pddlgym to the goal.
    step: bool,
}

fn atoms_text(planner: &Planner, s: &State) -> Vec<String> {
    s.atoms()
        .iter()
        .map(|a| a.display(&planner.symbols))
        .collect()
}

/// The manifest entry of one export: domain and problems written to `dir`, with capel's
/// plan, its successor distributions, and which judges apply. Returns the entry and the
/// number of tasks capel solves.
fn export(
    dir: &Path,
    name: &str,
    (model, form): (&Model, PpddlForm),
    domain: &Domain,
    problems: &[Problem],
    types: &[String],
) -> (Value, usize) {
    std::fs::create_dir_all(dir).unwrap();
    let domain_file = dir.join("domain.pddl");
    let text = ppddl_domain(model, domain, form);
    std::fs::write(&domain_file, &text).unwrap();
    eprintln!(
        "{name}: {} actions, {} bytes",
        text.matches("(:action ").count(),
        text.len()
    );
    let dname = ppddl_domain_name(model, domain);
    let mut out = Vec::new();
    let mut solved = 0;
    for p in problems {
        let t = &p.task;
        let file = dir.join(format!("problem-{}.pddl", t.name));
        std::fs::write(&file, ppddl_problem(t, domain, &dname)).unwrap();
        let objects: Vec<&str> = t.objects.iter().map(String::as_str).collect();
        let grasp: Vec<&str> = t.graspable.iter().map(String::as_str).collect();
        let mut planner = Planner::new(model, domain, &objects, &grasp).unwrap();
        let start = planner.state(&t.atoms).unwrap();
        let (goal, exact) = planner.goal(&t.goal).unwrap();
        let mut steps: Vec<(String, String)> = Vec::new();
        if planner.goal_reachable(&goal, &start) {
            let params = PradaParams {
                horizon: t.max_actions,
                seed: 1,
                ..PradaParams::default()
            };
            let pl = plan(&planner.grounding, &planner.belief(&start), &goal, &params);
            for s in &pl.steps {
                let ga = &planner.grounding.actions[s.action];
                steps.push((
                    planner.names[ga.action].clone(),
                    planner.symbols.object_name(ga.object).to_string(),
                ));
            }
        }
        let goal_step = exact_goal_step(&planner, &start, &exact, &steps);
        if goal_step.is_some() {
            solved += 1;
        }
        // States: the start, then every state the plan's steps reach with positive
        // probability, breadth first.
        let mut states = vec![start.clone()];
        let mut frontier = vec![start.clone()];
        for (a, o) in steps.iter().take(goal_step.unwrap_or(0)) {
            let ai = planner.names.iter().position(|n| n == a).unwrap();
            let oi = planner.symbols.object(o).unwrap();
            let mut next = Vec::new();
            for s in &frontier {
                for (pr, s2) in successors(&planner.rule_sets[ai], oi, s) {
                    if pr > 0.0 && !states.contains(&s2) && states.len() < MAX_STATES {
                        states.push(s2.clone());
                        next.push(s2);
                    }
                }
            }
            frontier = next;
        }
        let mut cases = Vec::new();
        for s in &states {
            let text: Vec<String> = atoms_text(&planner, s)
                .into_iter()
                .filter(|a| !types.iter().any(|t| a.starts_with(&format!("({t} "))))
                .collect();
            for (ai, rs) in planner.rule_sets.iter().enumerate() {
                for &o in &planner.graspable {
                    let succ: Vec<Value> = successors(rs, o, s)
                        .into_iter()
                        .map(|(p, s2)| {
                            let atoms: Vec<String> = atoms_text(&planner, &s2)
                                .into_iter()
                                .filter(|a| !types.iter().any(|t| a.starts_with(&format!("({t} "))))
                                .collect();
                            json!([p, atoms])
                        })
                        .collect();
                    cases.push(json!({
                        "state": text,
                        "action": planner.names[ai],
                        "object": planner.symbols.object_name(o),
                        "successors": succ,
                    }));
                }
            }
        }
        out.push(json!({
            "task": t.name,
            "file": file,
            "plan": steps,
            "goal_step": goal_step,
            "fd": p.fd && goal_step.is_some(),
            "step": p.step,
            "goal": t.goal.literals.iter().filter(|l| l.positive).map(|l| {
                let args: Vec<String> = l.atom.args.iter().map(|a| a.ident().node.clone()).collect();
                format!("({} {})", l.atom.predicate.node, args.join(" "))
            }).collect::<Vec<_>>(),
            "cases": cases,
        }));
    }
    let form = match form {
        PpddlForm::Actions => "actions",
        PpddlForm::Rules => "rules",
    };
    (
        json!({"name": name, "form": form, "domain": domain_file, "problems": out}),
        solved,
    )
}

fn scenario_problems(path: &Path, step: bool) -> Vec<Problem> {
    let text = std::fs::read_to_string(path).unwrap();
    let sc = parse_scenario(&text, &path.display().to_string()).unwrap();
    let scene = Scene::load(&sc, path).unwrap();
    sc.tasks
        .iter()
        .map(|t| Problem {
            task: scene_task(
                &scene,
                &t.name.node,
                scene.config_index(&t.from.node).unwrap(),
                t.goal.clone(),
                t.max_actions.node as usize,
            )
            .unwrap(),
            fd: true,
            step,
        })
        .collect()
}

/// The relational latches tasks of `tests/fixtures/export/`: the latch scenario's objects
/// with `partOf` (knob of door, door and latch of frame).
fn latches_problems() -> Vec<Problem> {
    let objects: Vec<String> = (1..=8).map(|i| format!("o{i}")).collect();
    let fixed = [
        "(frame o1)",
        "(plane o2)",
        "(knob o3)",
        "(latch1 o4)",
        "(frame o5)",
        "(plane o6)",
        "(knob o7)",
        "(latch2 o8)",
        "(joint o2)",
        "(joint o4)",
        "(joint o6)",
        "(joint o8)",
        "(partOf o3 o2)",
        "(partOf o2 o1)",
        "(partOf o4 o1)",
        "(partOf o7 o6)",
        "(partOf o6 o5)",
        "(partOf o8 o5)",
    ];
    let task = |name: &str, state: &[&str], goal: &str| Problem {
        task: PpddlTask {
            name: name.to_string(),
            objects: objects.clone(),
            graspable: ["o3", "o4", "o7", "o8"].map(String::from).to_vec(),
            atoms: fixed.iter().chain(state).map(|s| s.to_string()).collect(),
            goal: parse_formula(goal, "goal").unwrap(),
            max_actions: 5,
        },
        fd: true,
        step: true,
    };
    let locked = [
        "(jointClosed o2)",
        "(jointClosed o4)",
        "(jointClosed o6)",
        "(jointClosed o8)",
    ];
    vec![
        task("open-first", &locked, "(and (jointOpen o2))"),
        task("open-second", &locked, "(and (jointOpen o6))"),
        task(
            "close-and-lock-first",
            &[
                "(jointOpen o2)",
                "(jointOpen o4)",
                "(jointClosed o6)",
                "(jointClosed o8)",
            ],
            "(and (jointClosed o2) (jointClosed o4))",
        ),
    ]
}

/// Where the exports go: `CAPEL_JUDGE_DIR` when set (to look at them), else a
/// temporary directory.
fn work_dir() -> (Option<tempfile::TempDir>, PathBuf) {
    match std::env::var_os("CAPEL_JUDGE_DIR") {
        Some(d) => {
            std::fs::create_dir_all(&d).unwrap();
            (None, PathBuf::from(d))
        }
        None => {
            let t = tempfile::tempdir().unwrap();
            let p = t.path().to_path_buf();
            (Some(t), p)
        }
    }
}

fn run_judge(manifest: &Value, dir: &Path) -> (String, bool) {
    let path = dir.join("manifest.json");
    std::fs::write(&path, serde_json::to_string(manifest).unwrap()).unwrap();
    let out = Command::new("python3")
        .arg(root().join("tests/interop/ppddl_judge.py"))
        .arg(&path)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    eprintln!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    (stdout, out.status.success())
}

fn summary(stdout: &str) -> Value {
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("summary "))
        .expect("the judge prints a summary");
    serde_json::from_str(line).unwrap()
}

#[test]
fn hand_models_step_to_their_goals_in_pddlgym_and_fast_downward_agrees() {
    if !judges_available() {
        return;
    }
    let (_keep, dir) = work_dir();
    let dir = dir.join("hand");
    std::fs::create_dir_all(&dir).unwrap();
    let furniture = read_domain(&root().join("domains/furniture/domain.capel"));
    let types = |d: &Domain| d.types.iter().map(|t| t.node.clone()).collect::<Vec<_>>();
    let bh_model = read_model(&root().join("tests/fixtures/rules/box-handle-hand.rules"));
    let rel = read_domain(&root().join("tests/fixtures/export/latches-rel.capel"));
    let lt_model = read_model(&root().join("tests/fixtures/export/latches-hand.rules"));
    let mut exports = Vec::new();
    for (form, suffix) in [(PpddlForm::Rules, "rules"), (PpddlForm::Actions, "actions")] {
        let (bh, bh_solved) = export(
            &dir.join(format!("box-handle-hand-{suffix}")),
            &format!("box-handle-hand-{suffix}"),
            (&bh_model, form),
            &furniture,
            &scenario_problems(&root().join("domains/furniture/box-handle.scenario"), true),
            &types(&furniture),
        );
        let (lt, lt_solved) = export(
            &dir.join(format!("latches-hand-{suffix}")),
            &format!("latches-hand-{suffix}"),
            (&lt_model, form),
            &rel,
            &latches_problems(),
            &types(&rel),
        );
        assert_eq!(
            (bh_solved, lt_solved),
            (2, 3),
            "capel solves every hand-written task"
        );
        exports.extend([bh, lt]);
    }
    let (stdout, ok) = run_judge(&json!({ "exports": exports }), &dir);
    assert!(ok, "a judge failed:\n{stdout}");
    let s = summary(&stdout);
    assert_eq!(s["problems"], 10);
    assert_eq!(s["stepped"], 10);
    assert_eq!(s["fd_compared"], 10);
    assert_eq!(s["rejected"], 0);
    assert_eq!(s["wrong_steps"], 0);
    // pddlgym reads the per-rule form; it has no conditional effects.
    assert_eq!(s["pddlgym_no_when"], 5);
}

/// The yardstick for a planner's plan length: the shortest prefix of capel's plan
/// `steps` after which the goal holds in some state the prefix reaches with positive
/// probability under capel's exact successors. (PRADA's own goal probability multiplies
/// the goal atoms' marginals, which is positive where no reachable state holds them all,
/// e.g. one push that closes one door or the other.)
fn exact_goal_step(
    planner: &Planner,
    start: &State,
    goal: &Goal,
    steps: &[(String, String)],
) -> Option<usize> {
    let holds = |s: &State| goal.iter().all(|&(atom, pos)| s.holds(atom) == pos);
    let mut frontier = vec![start.clone()];
    for (i, (a, o)) in steps.iter().enumerate() {
        let ai = planner.names.iter().position(|n| n == a)?;
        let oi = planner.symbols.object(o)?;
        let mut next: Vec<State> = Vec::new();
        for s in &frontier {
            for (p, s2) in successors(&planner.rule_sets[ai], oi, s) {
                if p > 0.0 && !next.contains(&s2) && next.len() < MAX_STATES {
                    next.push(s2);
                }
            }
        }
        if next.iter().any(holds) {
            return Some(i + 1);
        }
        frontier = next;
    }
    None
}

/// A Fast Downward plan shorter than capel's must reach the goal with positive
/// probability under capel's own semantics (all-outcomes reachability).
fn valid_under_capel(
    model: &Model,
    domain: &Domain,
    t: &PpddlTask,
    fd: &[(String, String)],
) -> bool {
    let objects: Vec<&str> = t.objects.iter().map(String::as_str).collect();
    let grasp: Vec<&str> = t.graspable.iter().map(String::as_str).collect();
    let mut planner = Planner::new(model, domain, &objects, &grasp).unwrap();
    let start = planner.state(&t.atoms).unwrap();
    let (_, goal) = planner.goal(&t.goal).unwrap();
    let mut frontier = vec![start];
    for (a, o) in fd {
        let ai = planner.names.iter().position(|n| n == a).unwrap();
        let oi = planner.symbols.object(o).unwrap();
        let mut next = Vec::new();
        for s in &frontier {
            for (p, s2) in successors(&planner.rule_sets[ai], oi, s) {
                if p > 0.0 && s2 != *s {
                    next.push(s2);
                }
            }
        }
        frontier = next;
    }
    frontier
        .iter()
        .any(|s| goal.iter().all(|&(atom, pos)| s.holds(atom) == pos))
}

/// The scenarios too large for the suite's run: the kitchen's 12 objects take Fast
/// Downward's translator about 14 s per task and export; the measurement run covers it.
const LARGE: [&str; 1] = ["kitchen"];

/// Two learned models per scenario but the large ones (seeds 1 and 2): about 3.5 minutes
/// on one core, most of it plado and Fast Downward.
#[test]
fn exports_of_two_learned_models_per_scenario_parse_step_and_plan_like_capel() {
    learned_models(2, false);
}

/// The measurement over every scenario and 10 learned models each (see CHANGELOG.md#ppddl-export-the-judges for its
/// time), on demand: `cargo test --test interop -- --ignored learned`.
#[test]
#[ignore = "minutes: the measurement run over 10 learned models per scenario"]
fn exports_of_learned_models_parse_step_and_plan_like_capel() {
    learned_models(MODELS_PER_SCENARIO, true);
}

/// Learns `models` models (seeds `1..=models`) for every scenario of
/// `domains/furniture/` (the [`LARGE`] ones with `large`), exports each (one action per
/// learned action) and judges them.
fn learned_models(models: u64, large: bool) {
    if !judges_available() {
        return;
    }
    let (_keep, dir) = work_dir();
    let dir = dir.join(format!("learned-{models}"));
    std::fs::create_dir_all(&dir).unwrap();
    let domain_path = root().join("domains/furniture/domain.capel");
    let domain = read_domain(&domain_path);
    let types: Vec<String> = domain.types.iter().map(|t| t.node.clone()).collect();
    let mut scenarios: Vec<PathBuf> = std::fs::read_dir(root().join("domains/furniture"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "scenario"))
        .filter(|p| large || !LARGE.iter().any(|l| p.file_stem().is_some_and(|s| s == *l)))
        .collect();
    scenarios.sort();
    let mut exports = Vec::new();
    let mut keep: Vec<(String, Model, Vec<Problem>)> = Vec::new();
    let mut solved = 0;
    for sc in &scenarios {
        let stem = sc.file_stem().unwrap().to_str().unwrap().to_string();
        let data = dir.join(format!("{stem}.jsonl"));
        capel_ok(&[
            "collect",
            sc.to_str().unwrap(),
            "-o",
            data.to_str().unwrap(),
        ]);
        // Pasula models for every seed, and one of change semantics, whose export has a
        // branch per pattern of options its rules' contexts leave open.
        let learned = (1..=models)
            .map(|seed| (seed, "pasula"))
            .chain([(1, "changes")]);
        for (seed, coverage) in learned {
            let name = match coverage {
                "pasula" => format!("{stem}-s{seed}"),
                _ => format!("{stem}-s{seed}-{coverage}"),
            };
            let rules = dir.join(format!("{name}.rules"));
            capel_ok(&[
                "learn",
                data.to_str().unwrap(),
                "--domain",
                domain_path.to_str().unwrap(),
                "--k",
                "9",
                "--seed",
                &seed.to_string(),
                "--coverage",
                coverage,
                "-o",
                rules.to_str().unwrap(),
            ]);
            let model = read_model(&rules);
            let problems = scenario_problems(sc, false);
            let (e, n) = export(
                &dir.join(&name),
                &name,
                (&model, PpddlForm::Actions),
                &domain,
                &problems,
                &types,
            );
            solved += n;
            exports.push(e);
            keep.push((name, model, problems));
        }
    }
    let (stdout, ok) = run_judge(&json!({"exports": exports}), &dir);
    let s = summary(&stdout);
    eprintln!(
        "{} exports, {} problems, {solved} solved by capel, summary {s}",
        exports.len(),
        s["problems"]
    );
    // A shorter Fast Downward plan is a failure only if capel's semantics cannot reach
    // the goal with it.
    let mut invalid = Vec::new();
    for line in stdout.lines() {
        let Ok(rec) = serde_json::from_str::<Value>(line) else {
            continue;
        };
        if rec["fd_shorter"].as_bool() != Some(true) {
            continue;
        }
        let (_, model, problems) = keep
            .iter()
            .find(|(n, _, _)| rec["export"] == n.as_str())
            .unwrap();
        let p = problems
            .iter()
            .find(|p| rec["task"] == p.task.name.as_str())
            .unwrap();
        let fd: Vec<(String, String)> = rec["fd_steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| {
                (
                    x[0].as_str().unwrap().to_string(),
                    x[1].as_str().unwrap().to_string(),
                )
            })
            .collect();
        if !valid_under_capel(model, &domain, &p.task, &fd) {
            invalid.push(line.to_string());
        }
    }
    eprintln!(
        "{} of {} shorter Fast Downward plans capel cannot execute",
        invalid.len(),
        s["fd_shorter"].as_u64().unwrap_or(0)
    );
    assert!(ok, "a judge failed:\n{stdout}");
    assert!(
        invalid.is_empty(),
        "Fast Downward plans capel cannot execute:\n{}",
        invalid.join("\n")
    );
    assert_eq!(s["rejected"], 0);
    assert_eq!(s["wrong_steps"], 0);
    assert_eq!(
        s["exports"].as_u64(),
        Some((models + 1) * scenarios.len() as u64)
    );
}

/// A model whose deictic references are over unary predicates only (no literal links
/// `?y` to `?x`), so plado's datalog sees the uniqueness of a reference as a negated
/// atom over otherwise unconnected variables (docs/src/interop.md#ppddl-export): in the box-handle
/// start states one reference is ambiguous and capel applies no rule; plado must agree.
#[test]
fn unlinked_deictic_references_step_like_capel_in_plado() {
    if !judges_available() {
        return;
    }
    let (_keep, dir) = work_dir();
    let dir = dir.join("unlinked");
    std::fs::create_dir_all(&dir).unwrap();
    let furniture = read_domain(&root().join("domains/furniture/domain.capel"));
    let types: Vec<String> = furniture.types.iter().map(|t| t.node.clone()).collect();
    let model = read_model(&root().join("tests/fixtures/export/ambiguous-refs.rules"));
    let (e, _) = export(
        &dir.join("ambiguous-refs"),
        "ambiguous-refs",
        (&model, PpddlForm::Actions),
        &furniture,
        &scenario_problems(&root().join("domains/furniture/box-handle.scenario"), false),
        &types,
    );
    let (stdout, ok) = run_judge(&json!({ "exports": [e] }), &dir);
    assert!(ok, "a judge failed:\n{stdout}");
    let s = summary(&stdout);
    assert_eq!(s["problems"], 2);
    assert_eq!(s["rejected"], 0);
    assert_eq!(s["wrong_steps"], 0);
}
