//! A small command-line cursor for the xtask subcommands.
//!
//! Accepts `--flag VALUE`, `--flag=VALUE` and bare switches; anything that
//! does not start with `--` is a positional argument. Kept by hand rather
//! than with a parser crate so that xtask builds fast on small machines.

use anyhow::{anyhow, bail, Context, Result};
use std::collections::VecDeque;
use std::str::FromStr;

/// One item read from the command line.
#[derive(Debug, PartialEq, Eq)]
pub enum Arg {
    /// `--name` or `--name=value` (the value, when given inline).
    Flag(String, Option<String>),
    Positional(String),
}

pub struct Args {
    items: VecDeque<String>,
}

impl Args {
    pub fn new(items: impl IntoIterator<Item = String>) -> Self {
        Args {
            items: items.into_iter().collect(),
        }
    }

    pub fn next_arg(&mut self) -> Option<Arg> {
        let item = self.items.pop_front()?;
        match item.strip_prefix("--") {
            Some(flag) if !flag.is_empty() => match flag.split_once('=') {
                Some((name, value)) => Some(Arg::Flag(name.to_string(), Some(value.to_string()))),
                None => Some(Arg::Flag(flag.to_string(), None)),
            },
            _ => Some(Arg::Positional(item)),
        }
    }

    /// The value of `--flag`: the inline `=value` or the next item.
    pub fn value(&mut self, flag: &str, inline: Option<String>) -> Result<String> {
        match inline {
            Some(value) => Ok(value),
            None => self
                .items
                .pop_front()
                .ok_or_else(|| anyhow!("--{flag} needs a value")),
        }
    }

    /// The value of `--flag`, parsed.
    pub fn parsed<T>(&mut self, flag: &str, inline: Option<String>) -> Result<T>
    where
        T: FromStr,
        T::Err: std::fmt::Display,
    {
        let text = self.value(flag, inline)?;
        text.parse::<T>()
            .map_err(|e| anyhow!("--{flag} {text:?}: {e}"))
    }
}

/// Refuses an inline value on a switch that takes none (`--parse=yes`).
pub fn no_value(flag: &str, inline: &Option<String>) -> Result<()> {
    match inline {
        Some(_) => bail!("--{flag} takes no value"),
        None => Ok(()),
    }
}

/// Parses `WxH`, e.g. `160x120`.
pub fn parse_size(text: &str) -> Result<(u32, u32)> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| anyhow!("size {text:?} is not WIDTHxHEIGHT"))?;
    let w: u32 = w
        .trim()
        .parse()
        .with_context(|| format!("width in {text:?}"))?;
    let h: u32 = h
        .trim()
        .parse()
        .with_context(|| format!("height in {text:?}"))?;
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        bail!("size {text:?} is out of range (1..=16384 each way)");
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Args {
        Args::new(list.iter().map(|s| s.to_string()))
    }

    #[test]
    fn flags_values_and_positionals() {
        let mut a = args(&["--only", "a/*", "--size=10x20", "x", "--parse"]);
        assert_eq!(a.next_arg(), Some(Arg::Flag("only".into(), None)));
        assert_eq!(a.value("only", None).unwrap(), "a/*");
        let Some(Arg::Flag(name, inline)) = a.next_arg() else {
            panic!("expected a flag")
        };
        assert_eq!(name, "size");
        assert_eq!(
            parse_size(&a.value("size", inline).unwrap()).unwrap(),
            (10, 20)
        );
        assert_eq!(a.next_arg(), Some(Arg::Positional("x".into())));
        assert_eq!(a.next_arg(), Some(Arg::Flag("parse".into(), None)));
        assert_eq!(a.next_arg(), None);
        assert!(a.value("jobs", None).is_err());
    }

    #[test]
    fn sizes() {
        assert_eq!(parse_size("160x120").unwrap(), (160, 120));
        assert!(parse_size("160").is_err());
        assert!(parse_size("0x5").is_err());
        assert!(parse_size("ax5").is_err());
    }
}
