//! Which file kind a text is, capel's or libPRADA's, judged by its content.

/// What a text file holds, judged by its content.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A capel model (`(model ...`).
    CapelModel,
    /// A capel domain (`(domain ...`).
    CapelDomain,
    /// capel experiences, JSON Lines.
    CapelExperiences,
    /// libPRADA rules (`ACTION:` blocks).
    PradaRules,
    /// libPRADA's symbol file (`name arity action|primitive ...` lines).
    PradaSymbols,
    /// libPRADA's state-action-state experiences.
    PradaExperiences,
}

/// The kind of `text` (`None` when it is none of them).
pub fn detect(text: &str) -> Option<FileKind> {
    let body: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with(';') && !l.starts_with('#'))
        .collect();
    let first = body.first()?;
    if first.starts_with("(model") {
        return Some(FileKind::CapelModel);
    }
    if first.starts_with("(domain") {
        return Some(FileKind::CapelDomain);
    }
    if first.starts_with('{') {
        return Some(FileKind::CapelExperiences);
    }
    if body.contains(&"ACTION:") {
        return Some(FileKind::PradaRules);
    }
    let symbol_line = |l: &&str| {
        let w: Vec<&str> = l.split_whitespace().collect();
        w.len() >= 3 && w[1].parse::<usize>().is_ok() && !w[0].contains('(')
    };
    if body.iter().all(|l| symbol_line(l) || l.starts_with('[')) {
        return Some(FileKind::PradaSymbols);
    }
    if first.contains('(') || first.is_empty() {
        return Some(FileKind::PradaExperiences);
    }
    None
}
