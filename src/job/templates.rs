//! Starter jobs for `plateshell init`, embedded in the binary from `templates/`.

/// (name, one-line description, TOML text) of every starter job.
pub const TEMPLATES: &[(&str, &str, &str)] = &[
    (
        "dome",
        "elliptic dome (ellipsoid cap), convex hexagonal panels",
        include_str!("../../templates/dome.toml"),
    ),
    (
        "saddle",
        "hyperbolic paraboloid roof, butterfly panels",
        include_str!("../../templates/saddle.toml"),
    ),
    (
        "freeform",
        "height field z = f(x, y), elliptic and hyperbolic regions",
        include_str!("../../templates/freeform.toml"),
    ),
];

/// The template called `name`.
pub fn template(name: &str) -> Option<&'static str> {
    TEMPLATES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, t)| *t)
}
