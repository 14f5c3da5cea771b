//! Argument parsing shared by the subcommands.

/// A clap value parser from a type's `FromStr`.
pub(super) fn parse_from_str<T: std::str::FromStr>(s: &str) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    s.parse::<T>().map_err(|e| e.to_string())
}
