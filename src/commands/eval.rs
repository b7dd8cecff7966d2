//! `capel eval SCENARIO... -o DIR`: the paper's evaluation sweep (collect, learn every
//! strategy x K x init x dataset, evaluate) and its report; see [`crate::eval`].

use crate::cluster::Strategy;
use std::path::{Path, PathBuf};

use crate::eval::{SweepArgs, merge, run_sweep};

/// Parses `5..12` (inclusive) or `5,6,9`.
pub fn parse_ks(s: &str) -> Result<Vec<usize>, String> {
    let bad = || format!("`{s}` is not a K range; write `5..12` or `5,6,9`");
    let ks: Vec<usize> = if let Some((a, b)) = s.split_once("..") {
        let a: usize = a.trim().parse().map_err(|_| bad())?;
        let b: usize = b.trim().parse().map_err(|_| bad())?;
        (a..=b).collect()
    } else {
        s.split(',')
            .map(|x| x.trim().parse().map_err(|_| bad()))
            .collect::<Result<_, _>>()?
    };
    if ks.is_empty() || ks.contains(&0) {
        return Err(bad());
    }
    Ok(ks)
}

/// Parses `all` or a comma-separated list of strategy names.
pub fn parse_strategies(s: &str) -> Result<Vec<Strategy>, String> {
    if s == "all" {
        return Ok(Strategy::ALL.to_vec());
    }
    s.split(',')
        .map(|x| {
            Strategy::parse(x.trim()).ok_or_else(|| {
                let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
                format!("unknown strategy `{x}`; use `all` or {}", names.join(", "))
            })
        })
        .collect()
}

/// Parses `I/N` (`0 <= I < N`).
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`{s}` is not a shard; write `I/N` with 0 <= I < N, e.g. `0/4`");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// `capel eval merge DIR... -o OUT`: joins the run files of sweep slices and builds the
/// report in `OUT`.
pub fn run_merge(dirs: &[PathBuf], out: &Path) -> miette::Result<()> {
    let copied = merge(dirs, out)?;
    eprintln!(
        "merged {} directories ({copied} new runs) into {}",
        dirs.len(),
        out.display()
    );
    Ok(())
}

/// Runs the sweep and prints where the report went.
pub fn run(args: &SweepArgs) -> miette::Result<()> {
    let start = std::time::Instant::now();
    let ran = run_sweep(args)?;
    eprintln!(
        "ran {ran} runs in {:.1} s; report in {} (runs.csv, timings.csv, summary.md, fig5-*.svg/png)",
        start.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}
