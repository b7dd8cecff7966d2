//! The process's exit status: 0 success, 1 a negative answer (problems found, files
//! differ, goal not reached, expectations failed), 2 an error.

use std::process::{ExitCode, Termination};

/// How a verb ended.
#[derive(Debug)]
pub enum Exit {
    Success,
    /// The answer is no: exit 1.
    Negative,
    /// The verb could not do its work: the report is printed, exit 2.
    Error(miette::Report),
}

impl Termination for Exit {
    fn report(self) -> ExitCode {
        let code = match self {
            Exit::Success => 0,
            Exit::Negative => 1,
            Exit::Error(r) => {
                eprintln!("{r:?}");
                2
            }
        };
        ExitCode::from(if super::out::failed() { 2 } else { code })
    }
}

impl From<miette::Result<bool>> for Exit {
    fn from(r: miette::Result<bool>) -> Self {
        match r {
            Ok(true) => Exit::Success,
            Ok(false) => Exit::Negative,
            Err(e) => Exit::Error(e),
        }
    }
}

impl From<miette::Result<()>> for Exit {
    fn from(r: miette::Result<()>) -> Self {
        r.map(|()| true).into()
    }
}
