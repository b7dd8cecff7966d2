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
    /// Learn one NID rule set per action symbol from experiences (no clustering).
    LearnRules(LearnRulesArgs),
    /// Draw new after-states for experiences from a model (ground-truth generator).
    Sample(SampleArgs),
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
    /// in the simulator, replanning after every step. Exit 0 on success.
    Plan {
        model: PathBuf,
        scenario: PathBuf,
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

fn parse_eff(s: &str) -> Result<capel::cluster::EffMode, String> {
    capel::cluster::EffMode::parse(s)
        .ok_or_else(|| format!("unknown penalty `{s}`; use `specialise` or `printed`"))
}

#[derive(Args)]
struct LearnRulesArgs {
    /// Experiences, one JSON object a line.
    data: PathBuf,
    /// The domain file declaring the predicates and actions.
    #[arg(long)]
    domain: PathBuf,
    /// Weight of the literal-count penalty.
    #[arg(long, default_value_t = capel::rules::DEFAULT_ALPHA)]
    alpha: f64,
    /// Probability the noise outcome gives any successor state.
    #[arg(long, default_value_t = capel::rules::DEFAULT_P_MIN)]
    p_min: f64,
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
                alpha: a.alpha,
                p_min: a.p_min,
                seed: a.seed,
                ..Default::default()
            };
            commands::learn_rules::run(&commands::learn_rules::LearnRulesArgs {
                data: &a.data,
                domain: &a.domain,
                params,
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
        Command::Sample(a) => commands::sample::run(&commands::sample::SampleArgs {
            model: &a.model,
            from: &a.from,
            domain: a.domain.as_deref(),
            seed: a.seed,
            out: &a.output,
        })
        .map(|()| true),
        Command::Plan {
            model,
            scenario,
            task,
            goal,
            from,
            execute,
            seed,
            horizon,
            samples,
            discount,
            shorten,
            domain,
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
        }),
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
