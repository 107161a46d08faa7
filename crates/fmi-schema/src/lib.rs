//! The words of a model description that every part of the project reads the same way, as
//! types: a variable's causality, variability and initial attribute (FMI 2.0 section 2.2.7,
//! FMI 3.0 section 2.4.7.4), the four FMI 2.0 scalar types, and the project's rule that turns an
//! FMI 2.0 value reference into its FMI 3.0 one ([`fmi3`]). No dependencies: the slave layer
//! (which every FMU links), the description reader, the code generator, the packer and the
//! engine all use it, so the rule and the names exist once.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

/// A word of a model description: its spelling in the XML both ways.
macro_rules! words {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $variant:ident = $text:literal,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $($(#[$vdoc])* $variant,)*
        }

        impl $name {
            /// Every value, in the standard's order.
            pub const ALL: &'static [$name] = &[$($name::$variant,)*];

            /// The attribute value as the XML spells it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }

            /// The value the XML spells `text`; None for any other spelling.
            pub fn from_name(text: &str) -> Option<Self> {
                match text {
                    $($text => Some($name::$variant),)*
                    _ => None,
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

words! {
    /// A variable's causality (FMI 2.0 section 2.2.7; FMI 3.0 section 2.4.7.4 adds
    /// structuralParameter).
    Causality {
        /// `parameter`: set before initialisation, fixed or tunable.
        Parameter = "parameter",
        /// `calculatedParameter`: computed from parameters at initialisation.
        CalculatedParameter = "calculatedParameter",
        /// `input`.
        Input = "input",
        /// `output`.
        Output = "output",
        /// `local`: readable, not for connections.
        Local = "local",
        /// `independent`: the time.
        Independent = "independent",
        /// `structuralParameter` (FMI 3.0 only): a parameter that sizes arrays.
        StructuralParameter = "structuralParameter",
    }
}

words! {
    /// A variable's variability (FMI 2.0 section 2.2.7).
    Variability {
        /// `constant`.
        Constant = "constant",
        /// `fixed`: changes only before initialisation ends.
        Fixed = "fixed",
        /// `tunable`: may change between steps (parameters).
        Tunable = "tunable",
        /// `discrete`.
        Discrete = "discrete",
        /// `continuous`.
        Continuous = "continuous",
    }
}

words! {
    /// A variable's initial attribute (FMI 2.0 section 2.2.7), with its defaults applied;
    /// `none` where no initial attribute applies (inputs, independent).
    Initial {
        /// `exact`: the start value is the value.
        Exact = "exact",
        /// `approx`: the start value is a guess the model may change at initialisation.
        Approx = "approx",
        /// `calculated`: computed at initialisation.
        Calculated = "calculated",
        /// No initial attribute applies.
        None = "none",
    }
}

words! {
    /// The four FMI 2.0 scalar types (an Enumeration is an Integer).
    VarType {
        /// fmi2Real.
        Real = "Real",
        /// fmi2Integer (also Enumeration).
        Integer = "Integer",
        /// fmi2Boolean.
        Boolean = "Boolean",
        /// fmi2String.
        String = "String",
    }
}

/// The project's FMI 3.0 value references, written once: unique per FMU in 3.0, per type in
/// 2.0, so a variable's FMI 3.0 reference is its FMI 2.0 one plus a fixed offset per type; the
/// independent variable `time` that FMI 3.0 requires is Float64 [`TIME_VALUE_REFERENCE`].
pub mod fmi3 {
    use super::VarType;

    /// The independent variable `time` (FMI 3.0 section 2.4.7.4 requires exactly one).
    pub const TIME_VALUE_REFERENCE: u32 = 40_000;

    /// The width of each type's range of FMI 3.0 value references: FMI 2.0 value references
    /// must stay below it.
    pub const TYPE_OFFSET_STRIDE: u32 = 10_000;

    /// The offset of a type's FMI 3.0 value references.
    pub const fn offset(ty: VarType) -> u32 {
        match ty {
            VarType::Real => 0,
            VarType::Integer => TYPE_OFFSET_STRIDE,
            VarType::Boolean => 2 * TYPE_OFFSET_STRIDE,
            VarType::String => 3 * TYPE_OFFSET_STRIDE,
        }
    }

    /// The FMI 3.0 value reference of the FMI 2.0 variable of type `ty` and reference `vr`
    /// (`vr` below [`TYPE_OFFSET_STRIDE`]: [`checked_value_reference`] says when it is not).
    pub const fn value_reference(ty: VarType, vr: u32) -> u32 {
        offset(ty) + vr
    }

    /// [`value_reference`], or None when `vr` lies outside the type's range.
    pub const fn checked_value_reference(ty: VarType, vr: u32) -> Option<u32> {
        if vr < TYPE_OFFSET_STRIDE {
            Some(value_reference(ty, vr))
        } else {
            None
        }
    }

    /// The FMI 2.0 value reference behind the FMI 3.0 reference `vr3` of type `ty`; None when
    /// `vr3` lies outside the type's range.
    pub const fn fmi2_value_reference(ty: VarType, vr3: u32) -> Option<u32> {
        let o = offset(ty);
        if vr3 >= o && vr3 - o < TYPE_OFFSET_STRIDE {
            Some(vr3 - o)
        } else {
            None
        }
    }

    /// The FMI 3.0 name of an FMI 2.0 type (a Real is a Float64, an Integer an Int32).
    pub const fn type_name(ty: VarType) -> &'static str {
        match ty {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_word_reads_back_from_its_spelling() {
        for c in Causality::ALL {
            assert_eq!(Causality::from_name(c.name()), Some(*c));
        }
        for v in Variability::ALL {
            assert_eq!(Variability::from_name(v.name()), Some(*v));
        }
        for i in Initial::ALL {
            assert_eq!(Initial::from_name(i.name()), Some(*i));
        }
        for t in VarType::ALL {
            assert_eq!(VarType::from_name(t.name()), Some(*t));
        }
        assert_eq!(Causality::from_name("Input"), None);
        assert_eq!(
            Causality::CalculatedParameter.to_string(),
            "calculatedParameter"
        );
    }

    #[test]
    fn value_references_map_both_ways_and_stay_in_their_types_range() {
        use fmi3::*;
        for &ty in VarType::ALL {
            for vr in [0, 1, 17, TYPE_OFFSET_STRIDE - 1] {
                let vr3 = value_reference(ty, vr);
                assert_eq!(checked_value_reference(ty, vr), Some(vr3));
                assert_eq!(fmi2_value_reference(ty, vr3), Some(vr), "{ty:?} {vr}");
            }
            assert_eq!(checked_value_reference(ty, TYPE_OFFSET_STRIDE), None);
            assert_eq!(
                fmi2_value_reference(ty, offset(ty) + TYPE_OFFSET_STRIDE),
                None
            );
            if offset(ty) > 0 {
                assert_eq!(fmi2_value_reference(ty, offset(ty) - 1), None);
            }
            assert_eq!(fmi2_value_reference(ty, TIME_VALUE_REFERENCE), None);
        }
        assert_eq!(value_reference(VarType::Integer, 0), 10_000);
        assert_eq!(type_name(VarType::Real), "Float64");
    }
}
