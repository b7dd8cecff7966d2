//! What every request shares: why it has no answer, its parameters read, its answer
//! written as JSON.

use serde::de::DeserializeOwned;
use serde_json::Value;

/// Why a request has no answer.
pub enum Failure {
    UnknownMethod,
    Params(String),
    /// The request is understood but cannot be done (formatting a file with a syntax
    /// error).
    Refused(String),
}

pub(super) fn params<T: DeserializeOwned>(v: Value) -> Result<T, Failure> {
    serde_json::from_value(v).map_err(|e| Failure::Params(format!("invalid parameters: {e}")))
}

pub(super) fn to_json(v: impl serde::Serialize) -> Result<Value, Failure> {
    serde_json::to_value(v).map_err(|e| Failure::Refused(e.to_string()))
}
