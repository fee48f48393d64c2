//! Where a space comes from: a built-in name, a space file, or a table written in place.
//!
//! An experiment's `space`, a goal catalog's `space` and a Python `space=` argument all take
//! the same three forms, and all three are read by [`SpaceRef`]:
//!
//! ```toml
//! space = "section4"                          # a built-in (crates/goalrl/spaces/*.toml)
//! space = "spaces/fine-17.toml"               # a space file, relative to the file naming it
//! space = { name = "mine", attributes = [ { name = "wR", binning = { kind = "uniform", min = "-pi", max = "pi", bins = 17 } } ] }
//! ```
//!
//! A space file holds exactly the table of the third form (`name`, `[[attributes]]`); the
//! built-ins are written in it, so `crates/goalrl/spaces/section4.toml` is a template. The
//! deserialiser is written by hand rather than derived as an untagged enum: an untagged enum
//! reports any mistake inside a written space as "did not match any variant", where this one
//! passes the space's own error through (an unknown field with its closest known one, a bad
//! binning kind).

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::path::Path;

use super::StateSpace;
use crate::error::Result;

/// A state space as a file or argument names it: a built-in or a space file by name, or
/// written in place.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum SpaceRef {
    /// A built-in space (`section4`, `section4-lr`, `section5`) or the path of a space file.
    Preset(String),
    /// A space written in place: a table of `name` and `attributes`.
    Inline(StateSpace),
}

impl Default for SpaceRef {
    /// Section 4's space, the default of every experiment.
    fn default() -> Self {
        SpaceRef::Preset("section4".into())
    }
}

impl SpaceRef {
    /// The state space meant, validated; a file's relative path resolves against `base` (the
    /// folder of the file that names it).
    pub fn resolve(&self, base: Option<&Path>) -> Result<StateSpace> {
        match self {
            SpaceRef::Preset(name) => {
                let builtin = crate::names::text(&super::SPACES, crate::names::Kind::Space, name).is_some();
                let path = crate::resolve_path(base, name, builtin);
                if !builtin && !Path::new(&path).exists() {
                    let names = crate::names::keys(&super::SPACES);
                    if let Some(e) = crate::names::misspelt(crate::names::Kind::Space.noun(), name, &names) {
                        return Err(e);
                    }
                }
                StateSpace::load(&path)
            }
            SpaceRef::Inline(s) => {
                s.validate(&format!("space `{}`", s.name))?;
                Ok(s.clone())
            }
        }
    }

    /// How errors name it: the name or path, or the written space's name.
    pub fn describe(&self) -> String {
        match self {
            SpaceRef::Preset(name) => format!("`{name}`"),
            SpaceRef::Inline(s) => format!("the space `{}` written in place", s.name),
        }
    }
}

impl<'de> Deserialize<'de> for SpaceRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SpaceRef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a built-in space's name, a space file, or a table of `name` and `attributes`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> std::result::Result<SpaceRef, E> {
                Ok(SpaceRef::Preset(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> std::result::Result<SpaceRef, A::Error> {
                StateSpace::deserialize(de::value::MapAccessDeserializer::new(m)).map(SpaceRef::Inline)
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::space::Binning;

    #[derive(Deserialize, Serialize)]
    struct Holder {
        space: SpaceRef,
    }

    #[test]
    fn three_forms_read_and_write_back() {
        let h: Holder = toml::from_str("space = \"section4\"").unwrap();
        assert_eq!(h.space, SpaceRef::default());
        assert_eq!(h.space.resolve(None).unwrap(), StateSpace::section4());
        let text = "space = { name = \"mine\", attributes = [ { name = \"wR\", binning = { kind = \"centred\", min = \"-pi\", max = \"pi\", values = 9 } }, { name = \"sL\", binning = { kind = \"binary\" } } ] }";
        let h: Holder = toml::from_str(text).unwrap();
        let s = h.space.resolve(None).unwrap();
        assert_eq!(s.names(), ["wR", "sL"]);
        assert_eq!(s.num_states(), 18);
        assert!(matches!(s.attributes[0].binning, Binning::Centred { values: 9, .. }));
        let back: Holder = toml::from_str(&toml::to_string(&h).unwrap()).unwrap();
        assert_eq!(back.space, h.space);
    }

    #[test]
    fn a_mistake_inside_a_written_space_is_named() {
        let e = toml::from_str::<Holder>("space = { name = \"m\", atributes = [] }")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("unknown field `atributes`"), "{e}");
        let e = toml::from_str::<Holder>(
            "space = { name = \"m\", attributes = [ { name = \"wR\", binning = { kind = \"even\" } } ] }",
        )
        .err()
        .unwrap()
        .to_string();
        assert!(e.contains("unknown variant `even`"), "{e}");
        let h: Holder = toml::from_str(
            "space = { name = \"m\", attributes = [ { name = \"speed\", binning = { kind = \"binary\" } } ] }",
        )
        .unwrap();
        let e = h.space.resolve(None).unwrap_err().to_string();
        assert!(
            e.contains("space `m`: field `attributes[0].name` `speed` is not something the e-puck observes"),
            "{e}"
        );
    }

    #[test]
    fn a_space_file_resolves_against_the_folder_that_names_it() {
        let dir = std::env::temp_dir().join(format!("goalrl-space-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = StateSpace::section4();
        s.name = "copy".into();
        std::fs::write(dir.join("copy.toml"), s.to_toml()).unwrap();
        let r = SpaceRef::Preset("copy.toml".into());
        assert_eq!(r.resolve(Some(&dir)).unwrap(), s);
        let e = SpaceRef::Preset("missing.toml".into())
            .resolve(Some(&dir))
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.toml"), "{e}");
        let e = SpaceRef::Preset("section44".into())
            .resolve(None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean `section4`?"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
