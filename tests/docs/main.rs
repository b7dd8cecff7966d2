//! The documentation checks itself: every command example of README.md and `docs/src/`
//! runs as written and prints what the text says it prints (trycmd), and every relative
//! link of the project's Markdown files reaches an existing file and heading.

mod examples;
mod links;
