//! The `capel` command line: parses arguments, installs the miette report hook and calls
//! one library function per verb.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use capel::commands;

#[derive(Parser)]
#[command(
    name = "capel",
    version,
    about = "Learn what a robot can do with furniture from its own experience (CAPEL)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum EvalCommand {
    /// Join the run files of sweep slices (`--shard`) and build the report in `-o OUT`.
    Merge {
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(short = 'o', long)]
        output: PathBuf,
    },
}

#[derive(Subcommand)]
enum Command {
    /// Parse and check domain, rule and scenario files; report every problem at once.
    Check {
        /// Files to check (`*.capel`, `*.rules`, `*.scenario`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The domain for models and scenarios (otherwise found by name, see README).
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Print files in canonical form.
    Fmt(FmtArgs),
    /// Run the expectations of scenario files in the simulator and report what passed.
    Test(TestArgs),
    /// Learn one NID rule set per action symbol from experiences (no clustering).
    LearnRules(LearnRulesArgs),
    /// Draw new after-states for experiences from a model (ground-truth generator).
    Sample(SampleArgs),
    /// A model's log-likelihood on experiences, per action (Pasula semantics).
    Score(ScoreArgs),
    /// Learn K actions (directions and NID rule sets) by clustering experiences (CAPEL).
    Learn(LearnArgs),
    /// Collect random experience in the simulator (JSON Lines, written atomically).
    Collect {
        scenario: PathBuf,
        /// Number of experiences (default: the scenario's `:experiences`).
        #[arg(short = 'n', long)]
        experiences: Option<u64>,
        /// Dataset seed (default: the scenario's `:seed`).
        #[arg(long)]
        seed: Option<u64>,
        #[arg(short = 'o', long)]
        output: PathBuf,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Run one push/pull action in the simulator and print its effect.
    Act {
        scenario: PathBuf,
        #[arg(long)]
        config: String,
        #[arg(long)]
        object: String,
        /// The direction in the object's frame, e.g. `--direction 1 0 0`.
        #[arg(long, num_args = 3, allow_negative_numbers = true, value_names = ["X", "Y", "Z"])]
        direction: Vec<f64>,
        /// Seed of the direction noise.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Draw the scene's colliders (front and top views) to a `.png` or `.svg`.
    Render {
        scenario: PathBuf,
        #[arg(long)]
        config: Option<String>,
        #[arg(short = 'o', long)]
        output: PathBuf,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Plan with a model from a scenario configuration (PRADA); `--execute` runs the plan
    /// in the simulator, replanning after every step. Exit 0 on success. `--replay RUN.json`
    /// reruns the planning episodes of a `capel eval` run file (exit 0: all reproduced).
    Plan {
        #[arg(required_unless_present = "replay")]
        model: Option<PathBuf>,
        #[arg(required_unless_present = "replay")]
        scenario: Option<PathBuf>,
        /// A task of the scenario (start configuration, goal, action limit).
        #[arg(long)]
        task: Option<String>,
        /// A goal such as "(and (jointOpen o2))" (overrides the task's).
        #[arg(long)]
        goal: Option<String>,
        /// The start configuration (overrides the task's).
        #[arg(long)]
        from: Option<String>,
        #[arg(long)]
        execute: bool,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, default_value_t = 5)]
        horizon: usize,
        #[arg(long, default_value_t = 500)]
        samples: usize,
        #[arg(long, default_value_t = 0.95)]
        discount: f64,
        /// A-PRADA: drop actions that do not add to the plan's value.
        #[arg(long)]
        shorten: bool,
        /// The direction noise's stream: noise is drawn from `experience_rng(seed, stream)`.
        #[arg(long, default_value_t = 0)]
        stream: u64,
        /// Rerun the planning episodes of a run file (`capel eval`'s `runs/*.json`), with
        /// its model, scenario, seeds and PRADA settings.
        #[arg(long, conflicts_with_all = ["model", "scenario", "goal", "from", "execute"])]
        replay: Option<PathBuf>,
        /// With `--replay`: only this repetition (0-based).
        #[arg(long, requires = "replay")]
        rep: Option<usize>,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// Export a model as a PPDDL domain (and, with a scenario, a problem per task or for
    /// `--task`).
    Export {
        /// Write PPDDL (the only format).
        #[arg(long, required = true)]
        ppddl: bool,
        model: PathBuf,
        #[arg(long)]
        scenario: Option<PathBuf>,
        #[arg(long, requires = "scenario")]
        task: Option<String>,
        #[arg(short = 'o', long)]
        output: PathBuf,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// The paper's evaluation: collect (or reuse) datasets, learn every strategy x K x init
    /// x dataset, run the centroid, distribution and planning tests, write the report.
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Eval {
        #[command(subcommand)]
        merge: Option<EvalCommand>,
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// The sweep directory (data/, runs/, runs.csv, summary.md, fig5-*.svg/png).
        #[arg(short = 'o', long, required = true)]
        output: Option<PathBuf>,
        /// Run one slice `I/N` of the sweep (runs whose index is I mod N); join the
        /// slices' directories with `capel eval merge`.
        #[arg(long, value_parser = commands::eval::parse_shard)]
        shard: Option<(usize, usize)>,
        /// Datasets per scenario, numbered 1.. (the number is the collection seed).
        #[arg(long, default_value_t = 3)]
        datasets: u64,
        /// Values of K: `5..12` (inclusive) or `5,6,9`.
        #[arg(long, default_value = "5..12", value_parser = commands::eval::parse_ks)]
        k: std::vec::Vec<usize>,
        /// Initialisations per setting, numbered 1.. (the clustering seed).
        #[arg(long, default_value_t = 5)]
        inits: u64,
        /// `all` or a comma-separated list.
        #[arg(long, default_value = "all", value_parser = commands::eval::parse_strategies)]
        strategies: std::vec::Vec<capel::cluster::Strategy>,
        /// Experiences per dataset (default: the scenario's `:collect :experiences`).
        #[arg(long)]
        experiences: Option<u64>,
        /// Threads (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Repetitions of the planning test per run, each with its own noise stream.
        #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..))]
        planning_reps: u64,
        /// Which experiences each printed rule set is learned from: `nearest` (default) or
        /// the cluster's `members` (Alg. 1 as written), see `capel learn --final`.
        #[arg(long = "final", default_value = "nearest", value_parser = parse_final)]
        final_models: capel::cluster::FinalModels,
        /// The alpha of the `nearest` rule sets: a number (default: the clustering's, 1e-5)
        /// or `auto` (cross-validated).
        #[arg(long, value_parser = parse_alpha)]
        final_alpha: Option<AlphaArg>,
        #[arg(long)]
        domain: Option<PathBuf>,
    },
    /// The main job on the embedded box-handle scenario: collect experience, learn with
    /// CAPEL, print the rules, plan and execute opening, then closing and locking the door.
    Demo {
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// How many actions to learn.
        #[arg(long, default_value_t = 9)]
        k: usize,
        /// Experiences to collect (default: the scenario's 500).
        #[arg(short = 'n', long)]
        experiences: Option<u64>,
        /// Keep the dataset and the model in this directory.
        #[arg(short = 'o', long)]
        output: Option<PathBuf>,
    },
    /// Convert between capel files and libPRADA's formats (rules, experiences, symbols),
    /// the direction from the input's content.
    Convert {
        input: PathBuf,
        #[arg(short = 'o', long)]
        output: PathBuf,
        /// The capel domain (needed to read libPRADA rules).
        #[arg(long)]
        domain: Option<PathBuf>,
        /// Also write libPRADA's `symbols.dat` here (capel model or experiences in).
        #[arg(long)]
        symbols: Option<PathBuf>,
    },
    /// Check URDF inertias against the collision geometry (exit 1 on a mismatch), or
    /// rewrite them with `--write`.
    UrdfInertia {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[arg(long)]
        write: bool,
    },
    /// Semantic diff of two models: exit 0 when equal, 1 when different, 2 on error.
    Diff {
        a: PathBuf,
        b: PathBuf,
        /// Probability changes up to this are not differences.
        #[arg(long, default_value_t = 1e-4)]
        tolerance: f64,
        /// Direction changes up to this many degrees are not differences.
        #[arg(long, default_value_t = 0.5)]
        angle_tolerance: f64,
    },
}

#[derive(Args)]
struct LearnArgs {
    /// Experiences, one JSON object a line.
    data: PathBuf,
    /// The domain file (its one action template is what c1..cK instantiate).
    #[arg(long)]
    domain: PathBuf,
    /// capel-simul, act-eff, eff-act, action-only, effect-only or random.
    #[arg(long, default_value = "capel-simul", value_parser = parse_strategy)]
    strategy: capel::cluster::Strategy,
    /// The number of actions to learn.
    #[arg(long, default_value_t = 9)]
    k: usize,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Weight of the literal-count penalty.
    #[arg(long, default_value_t = capel::rules::DEFAULT_ALPHA)]
    alpha: f64,
    /// Weight of the multi-effect penalty.
    #[arg(long, default_value_t = 1.0)]
    beta: f64,
    /// The multi-effect penalty: `specialise` (default) or Eq. 6 as `printed`.
    #[arg(long, default_value = "specialise", value_parser = parse_eff)]
    eff: capel::cluster::EffMode,
    /// Learn each action's printed rule set from the experiences whose nearest centroid
    /// it is (`nearest`, default: failures included) or from its cluster's members
    /// (`members`, Alg. 1 as written).
    #[arg(long = "final", default_value = "nearest", value_parser = parse_final)]
    final_models: capel::cluster::FinalModels,
    /// The rule learner's alpha for the printed `nearest` rule sets: a number (default:
    /// `--alpha`) or `auto` (one alpha for all, by cross-validated held-out likelihood;
    /// see README "Final models" for why it is not the default).
    #[arg(long, value_parser = parse_alpha)]
    final_alpha: Option<AlphaArg>,
    /// The rule file to write.
    #[arg(short, long)]
    output: PathBuf,
}

fn parse_strategy(s: &str) -> Result<capel::cluster::Strategy, String> {
    capel::cluster::Strategy::parse(s).ok_or_else(|| {
        let names: Vec<&str> = capel::cluster::Strategy::ALL
            .iter()
            .map(|x| x.name())
            .collect();
        format!("unknown strategy `{s}`; use one of {}", names.join(", "))
    })
}

fn parse_final(s: &str) -> Result<capel::cluster::FinalModels, String> {
    capel::cluster::FinalModels::parse(s)
        .ok_or_else(|| format!("unknown final models `{s}`; use `nearest` or `members`"))
}

fn parse_eff(s: &str) -> Result<capel::cluster::EffMode, String> {
    capel::cluster::EffMode::parse(s)
        .ok_or_else(|| format!("unknown penalty `{s}`; use `specialise` or `printed`"))
}

#[derive(Args)]
#[command(after_help = "Example: capel test domains/ --junit report.xml")]
struct TestArgs {
    /// Scenario files, or directories searched for `*.scenario` files.
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// The domain of the scenarios (otherwise found by name, see README).
    #[arg(long)]
    domain: Option<PathBuf>,
    /// Run only the expectations whose name contains this (settle checks are named
    /// `settle-CONFIG`).
    #[arg(long)]
    filter: Option<String>,
    /// The report on standard output: `text` or `json`.
    #[arg(long, default_value = "text", value_parser = ["text", "json"])]
    format: String,
    /// Also write the report as JUnit XML to this file.
    #[arg(long)]
    junit: Option<PathBuf>,
    /// Run only the snapshot expectations and show the diff of every changed snapshot.
    #[arg(long)]
    review: bool,
    /// Rewrite every snapshot that differs from the model learned now.
    #[arg(long)]
    accept: bool,
}

#[derive(Args)]
struct LearnRulesArgs {
    /// Experiences, one JSON object a line.
    data: PathBuf,
    /// The domain file declaring the predicates and actions.
    #[arg(long)]
    domain: PathBuf,
    /// Penalty per literal against the summed log-likelihood, or `auto`: chosen by
    /// k-fold cross-validated held-out likelihood.
    #[arg(long, default_value = "auto", value_parser = parse_alpha)]
    alpha: AlphaArg,
    /// Folds of `--alpha auto`.
    #[arg(long, default_value_t = capel::rules::learn::AlphaSearch::default().folds)]
    folds: usize,
    /// Probability the noise outcome gives any successor state.
    #[arg(long, default_value_t = capel::rules::DEFAULT_P_MIN)]
    p_min: f64,
    /// The least noise probability of any learned rule or default rule.
    #[arg(long, default_value_t = capel::rules::NOISE_FLOOR)]
    noise_floor: f64,
    /// How the search prices the default rule's experiences: `fitted`, `prada`, or
    /// `auto` (chosen with alpha by held-out likelihood; needs `--alpha auto`).
    #[arg(long, default_value = "auto", value_parser = parse_default_cost)]
    default_cost: CostArg,
    /// At most this many deictic references per rule.
    #[arg(long, default_value_t = capel::rules::learn::LearnParams::default().max_refs)]
    max_refs: usize,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The rule file to write.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Args)]
struct SampleArgs {
    /// The model to sample from.
    model: PathBuf,
    /// Experiences whose before-states and actions are kept.
    #[arg(long)]
    from: PathBuf,
    /// The model's domain file (otherwise found by name, see README).
    #[arg(long)]
    domain: Option<PathBuf>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The experience file to write.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Args)]
struct ScoreArgs {
    /// The model to score.
    model: PathBuf,
    /// Experiences, one JSON object a line.
    data: PathBuf,
    /// The model's domain file (otherwise found by name, see README).
    #[arg(long)]
    domain: Option<PathBuf>,
    /// Penalty per context, restriction and outcome literal (default: the model's
    /// `:alpha`, else 0.5).
    #[arg(long)]
    alpha: Option<f64>,
    /// Noise probability scale (default: the model's `:p-min`, else 1e-10).
    #[arg(long)]
    p_min: Option<f64>,
    /// Deictic references: `ordered` (capel's) or `joint` (libPRADA's).
    #[arg(long, default_value = "ordered", value_parser = parse_binding)]
    binding: capel::logic::Binding,
    /// The default rule's experiences: `model` (its outcomes) or `prada` (libPRADA's learner).
    #[arg(long, default_value = "model", value_parser = parse_default_pricing)]
    default: capel::rules::DefaultPricing,
    /// `text` or `json`.
    #[arg(long, default_value = "text", value_parser = parse_format)]
    format: commands::score::Format,
}

/// `--alpha auto` or a fixed value.
#[derive(Clone, Copy, Debug)]
struct AlphaArg(Option<f64>);

fn parse_alpha(s: &str) -> Result<AlphaArg, String> {
    if s == "auto" {
        return Ok(AlphaArg(None));
    }
    s.parse::<f64>()
        .ok()
        .filter(|a| a.is_finite() && *a >= 0.0)
        .map(|a| AlphaArg(Some(a)))
        .ok_or_else(|| format!("`{s}` is neither `auto` nor a non-negative number"))
}

/// `--default-cost auto` or a fixed pricing.
#[derive(Clone, Copy, Debug)]
struct CostArg(Option<capel::rules::DefaultCost>);

fn parse_default_cost(s: &str) -> Result<CostArg, String> {
    if s == "auto" {
        return Ok(CostArg(None));
    }
    capel::rules::DefaultCost::parse(s)
        .map(|c| CostArg(Some(c)))
        .ok_or_else(|| format!("unknown default cost `{s}`; use `auto`, `fitted` or `prada`"))
}

fn parse_binding(s: &str) -> Result<capel::logic::Binding, String> {
    capel::logic::Binding::parse(s)
        .ok_or_else(|| format!("unknown binding `{s}`; use `ordered` or `joint`"))
}

fn parse_default_pricing(s: &str) -> Result<capel::rules::DefaultPricing, String> {
    capel::rules::DefaultPricing::parse(s)
        .ok_or_else(|| format!("unknown default pricing `{s}`; use `model` or `prada`"))
}

fn parse_format(s: &str) -> Result<commands::score::Format, String> {
    match s {
        "text" => Ok(commands::score::Format::Text),
        "json" => Ok(commands::score::Format::Json),
        _ => Err(format!("unknown format `{s}`; use `text` or `json`")),
    }
}

#[derive(Args)]
struct FmtArgs {
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// List the files that would change and exit 1 if there are any.
    #[arg(long, conflicts_with = "write")]
    check: bool,
    /// Rewrite the files in place (atomically).
    #[arg(long)]
    write: bool,
}

fn main() -> ExitCode {
    miette::set_hook(Box::new(|_| {
        Box::new(
            miette::MietteHandlerOpts::new()
                .terminal_links(false)
                .context_lines(2)
                .build(),
        )
    }))
    .ok();
    let cli = Cli::parse();
    // `diff` reports errors with status 2, like diff(1); everything else with 1.
    let error_status = if matches!(cli.command, Command::Diff { .. }) {
        2
    } else {
        1
    };
    let result = match cli.command {
        Command::Check { files, domain } => {
            commands::check::run(&files, domain.as_deref()).map(|()| true)
        }
        Command::Test(a) => commands::test::run(&commands::test::TestArgs {
            paths: &a.paths,
            domain: a.domain.as_deref(),
            filter: a.filter.as_deref(),
            format: if a.format == "json" {
                commands::test::Format::Json
            } else {
                commands::test::Format::Text
            },
            junit: a.junit.as_deref(),
            review: a.review,
            accept: a.accept,
        }),
        Command::Fmt(a) => {
            let mode = match (a.check, a.write) {
                (true, _) => commands::fmt::Mode::Check,
                (_, true) => commands::fmt::Mode::Write,
                _ => commands::fmt::Mode::Stdout,
            };
            commands::fmt::run(&a.files, mode)
        }
        Command::LearnRules(a) => {
            let params = capel::rules::learn::LearnParams {
                alpha: a.alpha.0.unwrap_or(capel::rules::DEFAULT_ALPHA),
                p_min: a.p_min,
                noise_floor: a.noise_floor,
                default_cost: a.default_cost.0.unwrap_or_default(),
                max_refs: a.max_refs,
                seed: a.seed,
                ..Default::default()
            };
            let auto = a.alpha.0.is_none().then(|| {
                let search = capel::rules::learn::AlphaSearch {
                    folds: a.folds,
                    ..Default::default()
                };
                match a.default_cost.0 {
                    Some(c) => capel::rules::learn::AlphaSearch {
                        costs: vec![c],
                        ..search
                    },
                    None => search,
                }
            });
            commands::learn_rules::run(&commands::learn_rules::LearnRulesArgs {
                data: &a.data,
                domain: &a.domain,
                params,
                auto,
                out: &a.output,
            })
            .map(|()| true)
        }
        Command::Learn(a) => {
            let params = capel::cluster::Params {
                k: a.k,
                seed: a.seed,
                beta: a.beta,
                eff: a.eff,
                final_models: a.final_models,
                final_alpha: a.final_alpha.map_or(Some(a.alpha), |f| f.0),
                learn: capel::rules::learn::LearnParams {
                    alpha: a.alpha,
                    seed: a.seed,
                    ..Default::default()
                },
                ..Default::default()
            };
            commands::learn::run(&commands::learn::LearnArgs {
                data: &a.data,
                domain: &a.domain,
                strategy: a.strategy,
                params,
                out: &a.output,
            })
            .map(|()| true)
        }
        Command::Score(a) => commands::score::run(&commands::score::ScoreArgs {
            model: &a.model,
            data: &a.data,
            domain: a.domain.as_deref(),
            alpha: a.alpha,
            p_min: a.p_min,
            binding: a.binding,
            default: a.default,
            format: a.format,
        })
        .map(|()| true),
        Command::Sample(a) => commands::sample::run(&commands::sample::SampleArgs {
            model: &a.model,
            from: &a.from,
            domain: a.domain.as_deref(),
            seed: a.seed,
            out: &a.output,
        })
        .map(|()| true),
        Command::Plan {
            task,
            replay: Some(run),
            rep,
            ..
        } => commands::plan::run_replay(&run, rep, task.as_deref()),
        Command::Plan {
            model: Some(model),
            scenario: Some(scenario),
            task,
            goal,
            from,
            execute,
            seed,
            horizon,
            samples,
            discount,
            shorten,
            stream,
            domain,
            ..
        } => commands::plan::run(&commands::plan::PlanArgs {
            model: &model,
            scenario: &scenario,
            domain: domain.as_deref(),
            task: task.as_deref(),
            goal: goal.as_deref(),
            from: from.as_deref(),
            execute,
            params: capel::plan::PradaParams {
                discount,
                horizon,
                samples,
                seed,
                shorten,
            },
            stream,
        }),
        Command::Plan { .. } => Err(miette::miette!(
            help = "pass `MODEL SCENARIO`, or `--replay RUN.json`",
            "`capel plan` needs a model and a scenario"
        )),
        Command::Export {
            ppddl: _,
            model,
            scenario,
            task,
            output,
            domain,
        } => commands::export::run(
            &model,
            domain.as_deref(),
            scenario.as_deref(),
            task.as_deref(),
            &output,
        )
        .map(|()| true),
        Command::Eval {
            merge: Some(EvalCommand::Merge { dirs, output }),
            ..
        } => commands::eval::run_merge(&dirs, &output).map(|()| true),
        Command::Eval {
            merge: None,
            scenarios,
            output,
            shard,
            datasets,
            k,
            inits,
            strategies,
            experiences,
            jobs,
            planning_reps,
            final_models,
            final_alpha,
            domain,
        } => commands::eval::run(&capel::eval::SweepArgs {
            scenarios,
            domain,
            out: output.unwrap_or_default(),
            shard,
            datasets,
            ks: k,
            inits,
            strategies,
            experiences,
            jobs,
            planning_reps: planning_reps as usize,
            final_models,
            final_alpha: final_alpha.map_or(
                Some(capel::rules::learn::LearnParams::default().alpha),
                |f| f.0,
            ),
        })
        .map(|()| true),
        Command::Demo {
            seed,
            k,
            experiences,
            output,
        } => commands::demo::run(&commands::demo::DemoArgs {
            seed,
            k,
            experiences,
            out: output.as_deref(),
        }),
        Command::Collect {
            scenario,
            experiences,
            seed,
            output,
            domain,
        } => commands::collect::run(&scenario, domain.as_deref(), experiences, seed, &output)
            .map(|()| true),
        Command::Act {
            scenario,
            config,
            object,
            direction,
            seed,
            domain,
        } => {
            let d = [direction[0], direction[1], direction[2]];
            commands::act::run(&scenario, domain.as_deref(), &config, &object, d, seed)
                .map(|()| true)
        }
        Command::Render {
            scenario,
            config,
            output,
            domain,
        } => commands::render::run(&scenario, domain.as_deref(), config.as_deref(), &output)
            .map(|()| true),
        Command::Convert {
            input,
            output,
            domain,
            symbols,
        } => commands::convert::run(&input, &output, domain.as_deref(), symbols.as_deref())
            .map(|()| true),
        Command::UrdfInertia { files, write } => commands::urdf_inertia::run(&files, write),
        Command::Diff {
            a,
            b,
            tolerance,
            angle_tolerance,
        } => commands::diff::run(
            &a,
            &b,
            capel::diff::Tolerance {
                probability: tolerance,
                angle_deg: angle_tolerance,
            },
        ),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::from(error_status)
        }
    }
}
