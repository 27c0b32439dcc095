//! What the native binaries' command lines share.

use video_reflection::Method;

/// A method by its registry name, each listed with its description in `--help`; an unknown
/// name is refused with the list.
pub fn method_parser() -> impl clap::builder::TypedValueParser<Value = Method> {
    use clap::builder::TypedValueParser;
    let names =
        Method::all().map(|m| clap::builder::PossibleValue::new(m.name()).help(m.description()));
    clap::builder::PossibleValuesParser::new(names)
        .map(|name| name.parse().expect("clap passes only the registry's names"))
}
