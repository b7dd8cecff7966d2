//! libPRADA's state-action-state experiences (`StateTransition::read_SAS_SAS`) to and
//! from capel experience records.
//!
//! One experience: a line of the true atoms before (`box(11) on(22 13)`), the action
//! line (`push(12)`), a line of the atoms after, and a reward (capel writes 0), each
//! experience after a `#i` comment. libPRADA experiences carry no direction: read ones
//! get the placeholder `(1, 0, 0)`.

use std::fmt::Write as _;

use super::error::LibpradaError;
use super::text::{Objects, PLit, parse_lits, split_atom};
use crate::experience::Experience;

fn atom_text(l: &PLit, objects: &Objects, line: usize) -> Result<String, LibpradaError> {
    if !l.positive {
        return Err(LibpradaError::syntax(
            line,
            format!("a state holds true atoms only, found `{}`", l.write()),
        ));
    }
    let mut s = format!("({}", l.pred);
    for a in &l.args {
        let n: u32 = a.parse().map_err(|_| {
            LibpradaError::syntax(
                line,
                format!("`{a}` in `{}` is not an object number", l.write()),
            )
        })?;
        s.push(' ');
        s.push_str(&objects.name(n));
    }
    s.push(')');
    Ok(s)
}

/// Reads libPRADA experiences (a `# capel objects:` comment names the objects).
pub fn sas_to_experiences(text: &str) -> Result<Vec<Experience>, LibpradaError> {
    let mut objects = Objects::default();
    let mut lines: Vec<(usize, &str)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if let Some(o) = Objects::from_comment(l) {
            objects = o;
            continue;
        }
        let l = l.split('#').next().unwrap_or("").trim();
        if !l.is_empty() {
            lines.push((i + 1, l));
        }
    }
    let mut out = Vec::new();
    let mut at = 0;
    while at < lines.len() {
        if at + 2 >= lines.len() {
            return Err(LibpradaError::syntax(
                lines[at].0,
                "an experience needs a state, an action and a state line",
            ));
        }
        let state = |(n, l): (usize, &str)| -> Result<Vec<String>, LibpradaError> {
            parse_lits(l, n)?
                .iter()
                .map(|x| atom_text(x, &objects, n))
                .collect()
        };
        let before = state(lines[at])?;
        let (an, al) = lines[at + 1];
        let action = parse_lits(al, an)?;
        let [a] = action.as_slice() else {
            return Err(LibpradaError::syntax(an, "expected one action literal"));
        };
        let [arg] = a.args.as_slice() else {
            return Err(LibpradaError::unsupported(
                format!(
                    "line {an}: `{}` takes {} arguments",
                    a.write(),
                    a.args.len()
                ),
                "capel experiences act on one object",
            ));
        };
        let n: u32 = arg
            .parse()
            .map_err(|_| LibpradaError::syntax(an, format!("`{arg}` is not an object number")))?;
        let after = state(lines[at + 2])?;
        at += 3;
        // An optional reward line.
        if at < lines.len() && lines[at].1.parse::<f64>().is_ok() {
            at += 1;
        }
        out.push(Experience {
            scenario: None,
            dataset_seed: None,
            index: None,
            action: Some(a.pred.clone()),
            object: objects.name(n),
            direction: [1.0, 0.0, 0.0],
            executed_direction: None,
            before,
            after,
            joints_before: None,
            joints_after: None,
            termination: None,
            peak_force: None,
            extra: Default::default(),
        });
    }
    Ok(out)
}

/// Writes experiences in libPRADA's format; `default_action` names experiences without
/// an action symbol (the domain's template).
pub fn experiences_to_sas(
    experiences: &[Experience],
    default_action: &str,
) -> Result<String, LibpradaError> {
    let mut names: Vec<String> = Vec::new();
    let mut add = |n: &str| {
        if !names.iter().any(|x| x == n) {
            names.push(n.to_string());
        }
    };
    for e in experiences {
        add(&e.object);
        for a in e.before.iter().chain(&e.after) {
            let (_, args) = split_atom(a).ok_or_else(|| {
                LibpradaError::unsupported(
                    format!("`{a}` is not an atom"),
                    "write atoms as `(pred o1 o2)`",
                )
            })?;
            for x in args {
                add(x);
            }
        }
    }
    let objects = Objects::for_names(&names)?;
    let mut s = String::new();
    if objects.explicit {
        let _ = writeln!(s, "{}", objects.comment());
    }
    let state = |atoms: &[String]| -> String {
        let mut line = String::new();
        for a in atoms {
            if let Some((p, args)) = split_atom(a) {
                let nums: Vec<String> = args
                    .iter()
                    .map(|x| objects.number(x).unwrap_or_default().to_string())
                    .collect();
                let _ = write!(line, "{p}({}) ", nums.join(" "));
            }
        }
        line
    };
    for (i, e) in experiences.iter().enumerate() {
        let action = e.action.as_deref().unwrap_or(default_action);
        let _ = writeln!(s, "#{i}");
        let _ = writeln!(s, "{}", state(&e.before));
        let _ = writeln!(
            s,
            "{action}({})",
            objects.number(&e.object).unwrap_or_default()
        );
        let _ = writeln!(s, "{}", state(&e.after));
        let _ = writeln!(s, "0\n");
    }
    Ok(s)
}
